"""The episode loop of spacegnc: one loop, the papers' tasks as plug-ins, the graph launcher."""
