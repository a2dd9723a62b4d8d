"""ROS adapters of the plant: its markers."""
