"""`launch_yaml` as ROS 2 names it: the YAML front-end's Entity and Parser, and its source.

While a launch runs, `import launch_yaml` (and `launch_yaml.entity`, `launch_yaml.parser`) is
answered by this package (see compat_aliases).
"""

from ar4sim.launch import launch_description_sources
from ar4sim.launch.frontend.yaml_loader import YamlEntity as Entity
from ar4sim.launch.frontend.yaml_loader import YamlParser as Parser

__all__ = ["Entity", "Parser", "launch_description_sources"]
