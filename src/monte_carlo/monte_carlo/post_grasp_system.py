"""The ``post_grasp`` campaign system: paper 001's post-grasp reconfiguration, in process or as
the ROS graph.

The same campaign machinery as :mod:`.motion_sync_system` (fixed values, the task's draw with the
file's ``randomisation``, the fixed values again; the classical or a learned guidance) on the
:mod:`episode_loop.tasks.post_grasp` task. The four cumulative robustness cases of the paper and
the damping sensitivity are the shipped files ``post_grasp*.yaml``. Rows add paper 001's
columns: the target's mass and joint kind, the residual spin, the ee attitude error and the
ball joint's angle (its largest and its final value, for the oscillation of Fig. 10).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np
from episode_loop.tasks.post_grasp import TASK, PostGraspScenario

from .core.scenario_file import RunSpec
from .motion_sync_system import (
    SERIES_RATE_HZ,
    MotionSyncSystem,
    result_columns,
)


class PostGraspSystem(MotionSyncSystem):
    """Paper 001's post-grasp reconfiguration (cases 1-4 and the damping sweep)."""

    name = 'post_grasp'
    task = TASK
    parameters = ('mass', 'payload_kind', 'damping', 'residual_spin_deg', 'joint_offset_deg',
                  'goal_offset', 'goal_angle_deg')
    columns = (*parameters, 'first_entry', 'longest_inside', 'final_along', 'final_across',
               'final_attitude_deg', 'final_ee_attitude_deg', 'max_joint_angle_deg',
               'final_joint_angle_deg', 'min_singular_value', 'duration')

    def row(self, spec: RunSpec, scenario: PostGraspScenario,
            result: Mapping[str, Any]) -> dict:
        row = {
            'run': spec.index, 'success': bool(result['success']), 'cause': result['cause'],
            'mass': scenario.target.mass, 'payload_kind': scenario.payload_kind,
            'damping': scenario.damping,
            'residual_spin_deg': float(np.linalg.norm(scenario.residual_spin_deg)),
            'joint_offset_deg': float(np.abs(scenario.joint_offsets_deg).max()),
            'goal_offset': float(np.linalg.norm(scenario.goal_offset)),
            'goal_angle_deg': float(np.linalg.norm(scenario.goal_rotation_deg)),
            'duration': scenario.duration,
            **result_columns(result, scenario.monitor_rate_hz),
        }
        if 'ee_attitude' in result:
            joint = np.asarray(result['joint_angle'])
            row.update(final_ee_attitude_deg=math.degrees(result['ee_attitude'][-1]),
                       max_joint_angle_deg=math.degrees(joint.max()),
                       final_joint_angle_deg=math.degrees(joint[-1]))
            if scenario.payload_kind == 'spherical' and 'series' in row:   # Fig. 10
                step = max(1, round(scenario.monitor_rate_hz / SERIES_RATE_HZ))
                row['series'].update({key: np.asarray(result[key])[step - 1::step]
                                      for key in ('ee_attitude', 'joint_angle')})
        return row


SYSTEM = PostGraspSystem()
