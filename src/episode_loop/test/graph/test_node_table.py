"""One node table, three launchers: ``spacegnc launch`` (EpisodeGraph), the ros2 launch file and
docker/compose.yaml start the same nodes with the same parameters and remappings.

The launch file runs against tiny stand-ins of ``launch`` and ``launch_ros`` (not installed
here) that record each ``Node(...)``; its substitutions are evaluated as ``ros2 launch`` would
(a launch argument's value, a Python expression, then YAML as launch_ros types parameters).
"""

from __future__ import annotations

import importlib.util
import sys
import types
from pathlib import Path

import pytest
import yaml
from episode_loop import compose
from episode_loop.graph import EPISODE_NODES, EpisodeGraph
from episode_loop.graph_nodes import ARGUMENTS, EPISODE_GRAPH
from spacegnc_util.ros.topics import EPISODE_TOPICS, EVERY_NODE

PACKAGE = Path(__file__).resolve().parents[2]
LAUNCH_FILE = PACKAGE / 'launch' / 'motion_sync.launch.py'
COMPOSE_FILE = PACKAGE.parents[1] / 'docker' / 'compose.yaml'
RUN = Path('/run')

#: node name -> (package, executable, parameters, remappings), in start order.
Launched = dict[str, tuple[str, str, dict[str, object], list[tuple[str, str]]]]


def from_ros_args(package: str, executable: str, args: list[str]) -> tuple[str, tuple]:
    """A node's name and what it starts with, from its ``--ros-args`` (values parsed as YAML,
    as rcl parses ``-p name:=value``)."""
    name, parameters, remappings = executable, {}, []
    assert len(args) % 2 == 0, args
    for flag, assignment in zip(args[::2], args[1::2], strict=True):
        key, value = assignment.split(':=', 1)
        if flag == '-p':
            parameters[key] = yaml.safe_load(value)
        elif key == '__node':
            name = value
        else:
            assert flag == '-r', args
            remappings.append((key, value))
    return name, (package, executable, parameters, remappings)


def from_graph(record: Path | None = None, node_params=None, mode: str = 'lockstep',
               episode_file: Path = RUN / 'episode.yaml',
               result_file: Path = RUN / 'result.json') -> Launched:
    """What ``spacegnc launch`` starts (``EpisodeGraph.commands``, no process started)."""
    graph = EpisodeGraph(None, RUN, domain_id=1, mode=mode, record=record,
                         node_params=node_params or {})
    launched = {}
    for label, package, executable, args in graph.commands(episode_file, result_file):
        name, node = from_ros_args(package, executable, args)
        assert name == label
        launched[name] = node
    return launched


def from_compose(text: str) -> Launched:
    launched = {}
    for service, spec in yaml.safe_load(text)['services'].items():
        if service == 'episode':
            continue
        run, package, executable, ros_args, *args = spec['command']
        assert (run, ros_args) == ('run', '--ros-args')
        name, node = from_ros_args(package, executable, args)
        assert name == service
        launched[name] = node
    return launched


# --- the launch file, on stand-ins -----------------------------------------------------------
class Recorded:
    def __init__(self, *args, **kwargs) -> None:
        self.args, self.kwargs = args, kwargs


class LaunchConfiguration(Recorded):
    pass


class PythonExpression(Recorded):
    pass


class IfCondition(Recorded):
    pass


class Node(Recorded):
    pass


class DeclareLaunchArgument(Recorded):
    pass


class LaunchDescription(Recorded):
    pass


@pytest.fixture
def launch_file(monkeypatch):
    """``generate_launch_description`` of the launch file, ``launch``/``launch_ros`` faked."""
    fakes = {'launch': {'LaunchDescription': LaunchDescription},
             'launch.actions': {'DeclareLaunchArgument': DeclareLaunchArgument},
             'launch.conditions': {'IfCondition': IfCondition},
             'launch.substitutions': {'LaunchConfiguration': LaunchConfiguration,
                                      'PythonExpression': PythonExpression},
             'launch_ros': {}, 'launch_ros.actions': {'Node': Node}}
    for name, members in fakes.items():
        module = types.ModuleType(name)
        module.__dict__.update(members)
        monkeypatch.setitem(sys.modules, name, module)
    spec = importlib.util.spec_from_file_location('motion_sync_launch', LAUNCH_FILE)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.generate_launch_description


def evaluate(value, arguments: dict[str, str]):
    """A substitution as ``ros2 launch`` performs it."""
    if isinstance(value, LaunchConfiguration):
        return arguments[value.args[0]]
    if isinstance(value, PythonExpression):
        return eval(''.join(str(evaluate(part, arguments)) for part in value.args[0]))
    if isinstance(value, IfCondition):
        return bool(yaml.safe_load(str(evaluate(value.args[0], arguments))))
    return value


def from_launch_file(generate, **given: str) -> Launched:
    description = generate()
    (entities,) = description.args
    declared = {e.args[0]: e.kwargs for e in entities if isinstance(e, DeclareLaunchArgument)}
    assert set(declared) == set(ARGUMENTS)
    missing = [name for name, kwargs in declared.items()
               if 'default_value' not in kwargs and name not in given]
    assert not missing, f'launch arguments without a default: {missing}'
    arguments = {name: kwargs.get('default_value') for name, kwargs in declared.items()}
    arguments.update(given)
    launched = {}
    for node in (e for e in entities if isinstance(e, Node)):
        kw = node.kwargs
        if 'condition' in kw and not evaluate(kw['condition'], arguments):
            continue
        parameters = {}
        for group in kw['parameters']:
            for key, value in group.items():
                value = evaluate(value, arguments)
                if isinstance(value, str):       # a substitution's text: launch_ros types it
                    value = yaml.safe_load(value) if value else value
                if value != '':                   # the node's default, as on a command line
                    parameters[key] = value
        launched[kw['name']] = (kw['package'], kw['executable'], parameters,
                                [tuple(r) for r in kw.get('remappings', ())])
    return launched


# --- the three agree ---------------------------------------------------------------------------
@pytest.mark.parametrize('record', ['', '/bags/episode'])
@pytest.mark.parametrize('mode', ['lockstep', 'realtime'])
def test_the_launch_file_starts_what_spacegnc_launch_starts(launch_file, record, mode):
    expected = from_graph(Path(record) if record else None, mode=mode)
    launched = from_launch_file(launch_file, episode_file=str(RUN / 'episode.yaml'),
                                result_file=str(RUN / 'result.json'), mode=mode,
                                record=record)
    assert list(launched) == list(expected)
    assert launched == expected


def test_compose_starts_what_spacegnc_launch_starts_plus_its_container_delay():
    launched = from_compose(COMPOSE_FILE.read_text())
    expected = from_graph(node_params=compose.COMPOSE_PARAMS,
                          episode_file=Path('/episode/episode.yaml'),
                          result_file=Path('/episode/result.json'))
    assert list(launched) == list(expected)
    assert launched == expected


def test_the_committed_compose_file_is_the_generated_one():
    assert COMPOSE_FILE.read_text() == compose.compose_yaml(), (
        'docker/compose.yaml is stale: python -m episode_loop.compose > docker/compose.yaml')


# --- what spacegnc launch starts -------------------------------------------------------------
def test_spacegnc_launch_starts_the_episode_nodes_with_their_parameters():
    episode = f'episode_file:={RUN / "episode.yaml"}'
    result = f'result_file:={RUN / "result.json"}'
    graph = EpisodeGraph(None, RUN, domain_id=1, record=Path('/bag'),
                         node_params={'guidance': ('policy_file:=ppo',)})
    commands = graph.commands(RUN / 'episode.yaml', RUN / 'result.json')
    assert commands == [
        ('recorder', 'episode_bags', 'recorder',
         ['-p', 'output:=/bag', '-p', 'use_sim_time:=true']),
        ('episode_monitor', 'episode_loop', 'episode_monitor',
         ['-p', episode, '-p', result, '-p', 'use_sim_time:=true']),
        ('ctc_controller', 'ctc_controller', 'ctc_controller',
         ['-p', episode, '-p', 'use_sim_time:=true', '-p', 'mode:=lockstep']),
        ('guidance', 'drl_guidance', 'guidance',
         ['-p', episode, '-p', 'use_sim_time:=true', '-p', 'policy_file:=ppo']),
        ('nav_noise', 'navigation', 'nav_noise', ['-p', episode, '-p', 'use_sim_time:=true']),
        ('target_sim', 'target_sim', 'target_sim', ['-p', episode, '-p', 'use_sim_time:=true']),
        ('state_publisher', 'space_manipulator_dynamics', 'state_publisher',
         ['-p', episode, '-p', 'use_sim_time:=true']),
        ('plant_sim', 'space_manipulator_dynamics', 'plant_sim',
         ['-p', episode, '-p', 'mode:=lockstep', '-p', 'min_subscribers:=4',
          '-p', 'max_lead:=0.5', '-p', 'recorder:=recorder']),
    ]
    unrecorded = EpisodeGraph(None, RUN, domain_id=1).commands(RUN / 'e.yaml', RUN / 'r.json')
    assert [c[0] for c in unrecorded] == [name for _, name in EPISODE_NODES]
    assert unrecorded[-1][3][-4:] == ['-p', 'min_subscribers:=3', '-p', 'max_lead:=0.5']
    assert EPISODE_NODES == (
        ('episode_loop', 'episode_monitor'), ('ctc_controller', 'ctc_controller'),
        ('drl_guidance', 'guidance'), ('navigation', 'nav_noise'),
        ('target_sim', 'target_sim'), ('space_manipulator_dynamics', 'state_publisher'),
        ('space_manipulator_dynamics', 'plant_sim'))


def test_every_topic_is_published_by_a_node_of_the_table():
    nodes = {node.node_name for node in EPISODE_GRAPH}
    for topic in EPISODE_TOPICS.values():
        assert topic.publisher in nodes | {EVERY_NODE}, topic
