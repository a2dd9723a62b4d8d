"""The docking graph with real processes on loopback DDS, its own ROS_DOMAIN_ID: the episode
equals the in-process evaluation of its seed while bad commands are rejected and counted, and
the recorder writes every topic to MCAP."""

import math
import random
import threading
import time

import pytest
import rclpy
from episode_bags import info
from geometry_msgs.msg import WrenchStamped
from multi_agent_docking.core.episode import DockingEpisode, DockingEpisodeFile
from multi_agent_docking.core.evaluation import evaluate
from multi_agent_docking.core.lqr import LqrController
from multi_agent_docking.graph import DockingGraph
from multi_agent_docking.ros.messages import command_msg, command_topic
from spacegnc_util.ros.qos import EPISODE_QOS

SEED = 6     # the LQR docks all three at 60.8 s: time for the saboteur's discovery


def _inject_bad_commands(domain_id: int, stop: threading.Event) -> None:
    """NaN commands and a valid command with a future stamp, on chaser 0's command topic."""
    context = rclpy.Context()
    rclpy.init(context=context, domain_id=domain_id)
    node = rclpy.create_node('saboteur', context=context)
    pub = node.create_publisher(WrenchStamped, command_topic(0), EPISODE_QOS)
    try:
        while not stop.is_set():
            pub.publish(command_msg(0, (math.nan, 0.0, 0.0)))
            pub.publish(command_msg(999 * 10**9, (0.001, 0.0, 0.0)))
            time.sleep(0.5)
    finally:
        node.destroy_node()
        rclpy.shutdown(context=context)


def test_graph_episode_equals_in_process_with_bad_commands_rejected(tmp_path):
    episode = DockingEpisode(seed=SEED, guidance='lqr')
    domain_id = random.SystemRandom().randint(100, 232)
    # the plant starts once the saboteur is one of chaser 0's command publishers
    graph = DockingGraph(DockingEpisodeFile(episode), tmp_path, domain_id=domain_id,
                         record=tmp_path / 'bag',
                         node_params={'docking_plant': ('min_publishers:=4',)})
    stop = threading.Event()
    saboteur = threading.Thread(target=_inject_bad_commands, args=(domain_id, stop))
    saboteur.start()
    try:
        outcome = graph.run(timeout=180.0)
    finally:
        stop.set()
        saboteur.join()
    assert outcome.result is not None, (outcome.cause, outcome.logs)
    row = outcome.result
    rejected = row.pop('rejected')
    assert rejected.get('nan', 0) >= 1 and rejected.get('stamp', 0) >= 1
    (expected,) = evaluate(LqrController(episode.task), [SEED], episode.task, episode.comm)
    assert {k: row[k] for k in ('seed', 'success', 'cause', 'inter_collision')} == {
        k: expected[k] for k in ('seed', 'success', 'cause', 'inter_collision')}
    for key in ('min_distance', 'fuel_0', 'fuel_1', 'fuel_2'):
        assert row[key] == pytest.approx(expected[key], rel=1e-9)
    topics = {t.name: t.count for t in info(tmp_path / 'bag').topics}
    assert row['success'] and topics.get('/docking/chaser_0/odom', 0) >= 10 * 60
    assert topics.get('/docking/chaser_1/heard/chaser_2', 0) >= 60
    assert topics.get('/docking/chaser_2/command', 0) >= 60


def test_a_campaign_run_on_the_ros_backend_is_the_in_process_run(tmp_path):
    """With the shipped actors, so each guidance node's heard-state filter and shield are the
    in-process ones."""
    from monte_carlo.core.scenario_file import parse_campaign, run_spec
    from multi_agent_docking.campaign import SYSTEM
    campaign = parse_campaign({'system': 'docking', 'guidance': 'mappo', 'seed': 5}, 'test')
    (inproc,) = SYSTEM.run_batch([run_spec(campaign, 2)])
    spec = run_spec(campaign, 2, backend='ros', run_dir=str(tmp_path / 'run_2'),
                    domain_id=random.SystemRandom().randint(100, 232))
    (ros,) = SYSTEM.run_batch([spec])
    assert (ros['run'], ros['success'], ros['cause']) == (2, inproc['success'], inproc['cause'])
    # rel 1e-6: the float32 actor sees one observation in a node, a batch in process
    assert ros['fuel_mean'] == pytest.approx(inproc['fuel_mean'], rel=1e-6)
    assert ros['min_distance'] == pytest.approx(inproc['min_distance'], rel=1e-6)
    for off in ('heard_filter', 'shield'):     # each matters to this run: the nodes apply both
        ablated = parse_campaign({'system': 'docking', 'guidance': 'mappo', 'seed': 5,
                                  'fixed': {off: False}}, 'test')
        (row,) = SYSTEM.run_batch([run_spec(ablated, 2)])
        assert row['fuel_mean'] != pytest.approx(ros['fuel_mean'], rel=1e-6)
