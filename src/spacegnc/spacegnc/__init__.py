"""The ``spacegnc`` command (floor 6): subcommands are entry points of the packages owning them."""
