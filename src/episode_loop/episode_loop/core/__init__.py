"""One episode loop with the task as a plug-in: pure cores (no ROS imports)."""
