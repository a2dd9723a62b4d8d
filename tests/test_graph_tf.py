"""What RViz2 and Foxglove see of a recorded episode, checked without a GUI.

A recorded graph episode is read back with rosbags (an implementation independent of our
writer): the TF tree rebuilt from ``/tf`` and ``/tf_static`` connects every frame to ``world``
at every tick of the 100 Hz plant, with no gap; the end effector it gives is the plant's
forward kinematics (Pinocchio, from the recorded true states) to 1e-9; the URDF on
``robot_description`` parses with Pinocchio to the plant's model; the bag's times and the
transforms' stamps are one timeline that starts at a real date (a GUI shows no 1970).
"""

import json
import re
from collections import defaultdict
from datetime import UTC, datetime
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
import yaml
from episode_loop.graph import EpisodeGraph
from episode_loop.tasks.motion_sync import episode_setup
from episodes import near_goal
from rosbags.highlevel import AnyReader
from space_manipulator_dynamics.core.model import ServicerModel
from spacegnc_util.ros import topics as T
from spacegnc_util.ros.conversions import EPOCH_NS, ns_from_stamp

DT_NS = 10_000_000
DURATION = 3.0
TICKS = round(DURATION * 1e9 / DT_NS)
LINKS = ('base_link', *(f'link{i}' for i in range(1, 8)), 'ee')
VIZ = Path(__file__).resolve().parents[1] / 'src' / 'episode_loop' / 'viz'


def _se3(transform) -> pin.SE3:
    t, r = transform.translation, transform.rotation
    return pin.XYZQUATToSE3(np.array([t.x, t.y, t.z, r.x, r.y, r.z, r.w]))


@pytest.fixture(scope='module')
def recorded(tmp_path_factory):
    """A 3 s episode recorded by the graph, read back with rosbags: (setup, messages by
    topic as ``(log_ns, msg)``, the bag's type of each topic)."""
    tmp = tmp_path_factory.mktemp('tf')
    setup = episode_setup(near_goal(duration=DURATION))
    bag = tmp / 'bag'
    outcome = EpisodeGraph(setup, tmp / 'run', record=bag).run(240.0)
    assert outcome.result is not None, (outcome.cause, outcome.logs.get('state_publisher'))
    topics = {T.TF.resolved(), T.TF_STATIC.resolved(), T.ROBOT_DESCRIPTION.resolved(),
              T.JOINT_STATES.resolved(), T.BASE_ODOM.resolved(), T.EE_POSE.resolved(),
              T.TARGET_ODOM.resolved(), T.GRASP_POSE.resolved()}
    messages = defaultdict(list)
    with AnyReader([bag]) as reader:       # checks the schemas' RIHS01 hashes too
        types = {c.topic: c.msgtype for c in reader.connections}
        assert types[T.TF.resolved()] == 'tf2_msgs/msg/TFMessage'
        assert types[T.ROBOT_DESCRIPTION.resolved()] == 'std_msgs/msg/String'
        for connection, log_ns, raw in reader.messages(
                [c for c in reader.connections if c.topic in topics]):
            messages[connection.topic].append((log_ns, reader.deserialize(raw,
                                                                          connection.msgtype)))
    return setup, messages, types


def _tree(messages) -> dict[int, dict[str, tuple[str, pin.SE3]]]:
    """stamp -> child -> (parent, placement in parent) of ``/tf``, statics in every stamp."""
    static = {t.child_frame_id: (t.header.frame_id, _se3(t.transform))
              for _, msg in messages[T.TF_STATIC.resolved()] for t in msg.transforms}
    by_stamp: dict[int, dict[str, tuple[str, pin.SE3]]] = defaultdict(dict)
    for _, msg in messages[T.TF.resolved()]:
        for t in msg.transforms:
            by_stamp[ns_from_stamp(t.header.stamp)][t.child_frame_id] = (
                t.header.frame_id, _se3(t.transform))
    return {ns: {**static, **frames} for ns, frames in by_stamp.items()}


def _in_world(frames: dict[str, tuple[str, pin.SE3]], child: str) -> pin.SE3:
    """``child``'s placement in ``world``, walking up the tree (KeyError: not connected)."""
    placement, seen = pin.SE3.Identity(), set()
    while child != 'world':
        assert child not in seen, f'a loop at {child}'
        seen.add(child)
        parent, pMc = frames[child]
        placement, child = pMc * placement, parent
    return placement


def test_every_frame_is_connected_to_world_at_every_tick(recorded):
    _, messages, _ = recorded
    tree = _tree(messages)
    servicer_ticks = sorted(ns for ns, frames in tree.items() if 'base_link' in frames)
    # 100 Hz with no gap, from tick 0 to the episode's end.
    assert servicer_ticks == [k * DT_NS for k in range(TICKS + 1)]
    for ns in servicer_ticks:
        frames = tree[ns]
        for link in LINKS:
            _in_world(frames, link)
    # The target and the goal, every target period, from tick 0.
    for frame, topic in (('target', T.TARGET_ODOM), ('goal', T.GRASP_POSE)):
        ticks = [ns for ns, frames in sorted(tree.items()) if frame in frames]
        expected = [ns_from_stamp(m.header.stamp) for _, m in messages[topic.resolved()]]
        assert ticks == expected and ticks[0] == 0, frame
        assert all(tree[ns][frame][0] == 'world' for ns in ticks)


def test_the_ee_frame_is_the_plant_forward_kinematics(recorded):
    setup, messages, _ = recorded
    servicer = ServicerModel(setup.plant.config.servicer)
    tree = _tree(messages)
    joints = {ns_from_stamp(m.header.stamp): m for _, m in messages[T.JOINT_STATES.resolved()]}
    bases = {ns_from_stamp(m.header.stamp): m for _, m in messages[T.BASE_ODOM.resolved()]}
    ee_poses = {ns_from_stamp(m.header.stamp): m for _, m in messages[T.EE_POSE.resolved()]}
    assert set(joints) == set(bases) == set(ee_poses) == {k * DT_NS for k in range(TICKS + 1)}
    worst = 0.0
    for ns, js in joints.items():
        p, o = bases[ns].pose.pose.position, bases[ns].pose.pose.orientation
        q = np.concatenate(([p.x, p.y, p.z, o.x, o.y, o.z, o.w], js.position))
        fk = servicer.ee_placement(q)
        tf_ee = _in_world(tree[ns], 'ee')
        worst = max(worst, np.abs(tf_ee.homogeneous - fk.homogeneous).max())
        pose = ee_poses[ns].pose
        published = pin.XYZQUATToSE3(np.array([
            pose.position.x, pose.position.y, pose.position.z, pose.orientation.x,
            pose.orientation.y, pose.orientation.z, pose.orientation.w]))
        assert np.abs(tf_ee.homogeneous - published.homogeneous).max() <= 1e-9, ns
    assert worst <= 1e-9, worst


def test_log_times_and_stamps_are_one_timeline_from_the_epoch(recorded):
    """Foxglove plays by log time and looks transforms up by their stamps: both must be the
    episode's sim time from EPOCH_NS, 2000-01-01T12:00 UTC."""
    _, messages, _ = recorded
    assert datetime.fromtimestamp(EPOCH_NS / 1e9, UTC) == datetime(2000, 1, 1, 12, tzinfo=UTC)
    log_times = [log_ns for topic in messages.values() for log_ns, _ in topic]
    # logged on the recorder's sim clock (the plant's /clock; the statics before the first)
    assert EPOCH_NS <= min(log_times) and max(log_times) <= EPOCH_NS + TICKS * DT_NS
    stamps = [ns_from_stamp(t.header.stamp) for _, msg in messages[T.TF.resolved()]
              for t in msg.transforms]
    assert 0 <= min(stamps) and max(stamps) <= TICKS * DT_NS


def test_the_robot_description_is_the_plant_model(recorded):
    setup, messages, _ = recorded
    (_, description), = messages[T.ROBOT_DESCRIPTION.resolved()]
    parsed = pin.buildModelFromXML(description.data, pin.JointModelFreeFlyer())
    plant = ServicerModel(setup.plant.config.servicer).model
    assert list(parsed.names) == list(plant.names)
    assert [f.name for f in parsed.frames] == [f.name for f in plant.frames]
    for i in range(parsed.njoints):
        assert parsed.jointPlacements[i].isApprox(plant.jointPlacements[i], 1e-12)
        assert parsed.inertias[i].isApprox(plant.inertias[i], 1e-12)
    np.testing.assert_array_equal(parsed.lowerPositionLimit, plant.lowerPositionLimit)
    np.testing.assert_array_equal(parsed.effortLimit, plant.effortLimit)
    # The plant adds the rotors' armature to the URDF (config.joint_armature): the one
    # difference, and the only one.
    np.testing.assert_array_equal(parsed.armature[:6], plant.armature[:6])


def _rviz_topics(node) -> set[str]:
    """Every ``Topic: {Value: ...}`` and ``Description Topic`` of an RViz2 config."""
    found = set()
    if isinstance(node, dict):
        for key, value in node.items():
            if key in ('Topic', 'Description Topic') and isinstance(value, dict):
                found.add(value['Value'])
            found |= _rviz_topics(value)
    elif isinstance(node, list):
        for item in node:
            found |= _rviz_topics(item)
    return found


def test_the_shipped_rviz_and_foxglove_views_name_topics_the_bag_has(recorded):
    """What a GUI would subscribe to is in every recorded bag, with the type it draws."""
    _, _, types = recorded
    rviz = yaml.safe_load((VIZ / 'episode.rviz').read_text())
    assert rviz['Visualization Manager']['Global Options']['Fixed Frame'] == 'world'
    wanted = {'/robot_description': 'std_msgs/msg/String',
              '/target/markers': 'visualization_msgs/msg/MarkerArray',
              '/target/grasp/pose': 'geometry_msgs/msg/PoseStamped',
              '/servicer/ee/pose': 'geometry_msgs/msg/PoseStamped'}
    assert _rviz_topics(rviz) == set(wanted)
    layout = json.loads((VIZ / 'foxglove_episode.json').read_text())
    panels = layout['configById']
    named = set(panels['3D!servicer']['topics']) | {
        panels['3D!servicer']['layers']['urdf']['topic'],
        panels['DiagnosticStatusPanel!monitor']['topicToRender']}
    for panel in panels.values():
        named |= {re.match(r'(/[\w/]+)', p['value']).group(1) for p in panel.get('paths', ())}
    wanted |= {'/servicer/markers': 'visualization_msgs/msg/MarkerArray',
               '/episode/status': 'diagnostic_msgs/msg/DiagnosticArray'}
    assert named == set(wanted)
    assert {topic: types.get(topic) for topic in wanted} == wanted
    assert {T.TF.resolved(), T.TF_STATIC.resolved()} <= set(types)
    # Every panel the layout places has a configuration, and only those.
    placed = re.findall(r'"([\w]+![\w]+)"', json.dumps(layout['layout']))
    assert sorted(placed) == sorted(panels)
