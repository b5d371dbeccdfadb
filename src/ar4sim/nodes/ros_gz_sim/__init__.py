"""Package `ros_gz_sim`: the world server (`gz_server`) and the spawner (`create`)."""
