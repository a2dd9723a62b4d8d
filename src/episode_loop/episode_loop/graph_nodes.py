"""The node table of the episode graph: one place that says which nodes an episode runs.

Three launchers start the same nodes with the same parameters from it: ``spacegnc launch``
(:class:`episode_loop.graph.EpisodeGraph`, one process per node), the ros2 launch file
(``launch/motion_sync.launch.py``) and ``docker/compose.yaml`` (written by
:mod:`episode_loop.compose`). ``test/graph/test_node_table.py`` builds all three and compares
them. The docking graph has a table of its own (``multi_agent_docking.graph``) on the same
:class:`NodeSpec`.

A parameter's value is fixed, or one of a run's :data:`ARGUMENTS` (:class:`Arg`: the episode
file, the result file, the mode, the bag directory), or depends on whether the run is recorded
(:class:`IfRecording`). Topics are the table of :mod:`spacegnc_util.ros.topics`; no node of the
episode needs a remapping.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

ParamValue = str | int | float | bool


@dataclass(frozen=True)
class Arg:
    """The value a run gives ``name`` (one of :data:`ARGUMENTS`): ``spacegnc launch`` its
    paths and options, the launch file its launch argument of that name."""

    name: str


@dataclass(frozen=True)
class IfRecording:
    """``yes`` when the run records a bag (its ``record`` argument is set), else ``no``."""

    yes: ParamValue
    no: ParamValue


Value = ParamValue | Arg | IfRecording

#: A run's arguments: name -> (default, None where the run must give it; description).
ARGUMENTS: dict[str, tuple[str | None, str]] = {
    'episode_file': (None, 'episode YAML written by spacegnc'),
    'mode': ('lockstep', 'lockstep or realtime'),
    'result_file': ('', 'where the monitor writes the verdict'),
    'record': ('', 'rosbag2 directory to record to ("" = none)'),
}
EPISODE_FILE, MODE, RESULT_FILE, RECORD = (Arg(name) for name in ARGUMENTS)


@dataclass(frozen=True)
class NodeSpec:
    """One node of a graph: ``executable`` of ``package``, run as node ``name`` (default: the
    executable's name) with ``parameters`` and topic ``remappings``; a ``recording`` node runs
    only when the run records."""

    package: str
    executable: str
    parameters: tuple[tuple[str, Value], ...] = ()
    name: str = ''
    remappings: tuple[tuple[str, str], ...] = ()
    recording: bool = False

    @property
    def node_name(self) -> str:
        return self.name or self.executable

    def runs(self, args: Mapping[str, ParamValue]) -> bool:
        """Whether this node runs in a run of ``args``."""
        return not self.recording or bool(args['record'])

    def resolved(self, args: Mapping[str, ParamValue]) -> dict[str, ParamValue]:
        """The parameters with the run's values of ``args`` (every :data:`ARGUMENTS` name)."""
        return {name: resolve(value, args) for name, value in self.parameters}

    def ros_args(self, args: Mapping[str, ParamValue]) -> list[str]:
        """The ``--ros-args`` of the node in a run of ``args``: ``-p name:=value`` for each
        parameter (an empty string left out: the node's default, as ``-p name:=`` does not
        parse), then ``-r from:=to`` for the node's name and each remapping."""
        out = []
        for name, value in self.resolved(args).items():
            if value != '':
                out += ['-p', f'{name}:={format_value(value)}']
        if self.node_name != self.executable:
            out += ['-r', f'__node:={self.node_name}']
        for source, target in self.remappings:
            out += ['-r', f'{source}:={target}']
        return out


def resolve(value: Value, args: Mapping[str, ParamValue]) -> ParamValue:
    """``value`` in a run of ``args``."""
    if isinstance(value, Arg):
        return args[value.name]
    if isinstance(value, IfRecording):
        return value.yes if args['record'] else value.no
    return value


def format_value(value: ParamValue) -> str:
    """A parameter value as ``-p name:=value`` writes it (YAML: ``true``, ``0.5``)."""
    return ('true' if value else 'false') if isinstance(value, bool) else str(value)


def run_arguments(episode_file: str, result_file: str = '', mode: str = 'lockstep',
                  record: str = '') -> dict[str, str]:
    """A run's :data:`ARGUMENTS` as plain values."""
    return {'episode_file': episode_file, 'mode': mode, 'result_file': result_file,
            'record': record}


#: The recorder, first: it must see every message of tick 0 (the plant waits for it too).
RECORDER = NodeSpec('episode_bags', 'recorder', (('output', RECORD), ('use_sim_time', True)),
                    recording=True)

#: Every node of a motion-synchronisation episode, in start order: the recorder when the run
#: records, the listeners, the plant last (it is the clock, and waits for the others).
EPISODE_GRAPH = (
    RECORDER,
    NodeSpec('episode_loop', 'episode_monitor', (
        ('episode_file', EPISODE_FILE), ('result_file', RESULT_FILE), ('use_sim_time', True))),
    NodeSpec('ctc_controller', 'ctc_controller', (
        ('episode_file', EPISODE_FILE), ('use_sim_time', True), ('mode', MODE))),
    NodeSpec('drl_guidance', 'guidance', (
        ('episode_file', EPISODE_FILE), ('use_sim_time', True))),
    NodeSpec('navigation', 'nav_noise', (
        ('episode_file', EPISODE_FILE), ('use_sim_time', True))),
    NodeSpec('target_sim', 'target_sim', (
        ('episode_file', EPISODE_FILE), ('use_sim_time', True))),
    # TF and robot_description for RViz2 and Foxglove: a listener nothing waits for (the
    # states' transient-local history gives it tick 0 however late it joins).
    NodeSpec('space_manipulator_dynamics', 'state_publisher', (
        ('episode_file', EPISODE_FILE), ('use_sim_time', True))),
    # Tick 0 waits for the subscribers of servicer/joint_states: nav_noise, the monitor and
    # state_publisher (and the recorder); the plant leads the monitor by 0.5 s at most.
    NodeSpec('space_manipulator_dynamics', 'plant_sim', (
        ('episode_file', EPISODE_FILE), ('mode', MODE),
        ('min_subscribers', IfRecording(4, 3)), ('max_lead', 0.5),
        ('recorder', IfRecording(RECORDER.node_name, '')))),
)
