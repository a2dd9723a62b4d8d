"""The tasks on the episode loop, by name (imported only when named)."""

from __future__ import annotations

import importlib

from ..core.task import Task

#: Task name -> ``module:attribute`` of its :class:`~episode_loop.core.task.Task`.
TASKS = {
    'motion_sync': 'episode_loop.tasks.motion_sync:TASK',
    'post_grasp': 'episode_loop.tasks.post_grasp:TASK',
    'capture': 'episode_loop.tasks.capture:TASK',
}


def get_task(name: str) -> Task:
    """The task ``name``; a ValueError naming ``task`` if there is none."""
    if name not in TASKS:
        raise ValueError(f'task: unknown task {name!r} (one of {", ".join(TASKS)})')
    module_name, attribute = TASKS[name].split(':')
    return getattr(importlib.import_module(module_name), attribute)
