"""Pure cores of multi-agent docking: no ROS imports."""
