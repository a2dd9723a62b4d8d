"""What every spacegnc package shares: validated configs from YAML, and the ROS plumbing."""
