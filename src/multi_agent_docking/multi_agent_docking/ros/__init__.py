"""ROS adapters of the docking graph (messages, topics)."""
