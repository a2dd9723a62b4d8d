"""ROS adapters of the docking graph (messages, topic names)."""
