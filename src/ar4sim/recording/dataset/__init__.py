"""LeRobot v3.0 datasets: written with numpy, pyarrow and ffmpeg, from the live graph or a bag.

`layout` names the files and features, `writer` writes episodes, `stats` computes what
policies normalise with, `validate` checks a dataset the way lerobot's loader would,
`recorder` samples the graph into episodes, `from_bag` does the same from a rosbag2 bag,
and `replay` drives an arm through a recorded episode. Errors derive from `DatasetError`.
"""

from ar4sim.recording.dataset.layout import DatasetError

__all__ = ["DatasetError"]
