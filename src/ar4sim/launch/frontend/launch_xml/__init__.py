"""`launch_xml` as ROS 2 names it: the XML front-end's Entity and Parser, and its source.

While a launch runs, `import launch_xml` (and `launch_xml.entity`, `launch_xml.parser`) is
answered by this package (see compat_aliases).
"""

from ar4sim.launch import launch_description_sources
from ar4sim.launch.frontend.xml_loader import XmlEntity as Entity
from ar4sim.launch.frontend.xml_loader import XmlParser as Parser

__all__ = ["Entity", "Parser", "launch_description_sources"]
