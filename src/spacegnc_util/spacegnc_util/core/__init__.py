"""Pure helpers: field-named validation and dataclasses from plain data (no ROS imports)."""
