"""Campaigns of spacegnc, and the ``spacegnc`` subcommands episode, launch, mc and report."""
