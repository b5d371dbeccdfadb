"""Robot descriptions: xacro processing, the URDF model, URDF to MuJoCo, SRDF."""
