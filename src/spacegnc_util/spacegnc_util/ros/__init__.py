"""ROS adapters shared by every spacegnc node (cores never import this subpackage)."""
