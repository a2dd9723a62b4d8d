"""The docking graph with real processes on loopback DDS, its own ROS_DOMAIN_ID: the episode
equals the in-process evaluation of its seed while bad commands from another node are rejected
and counted (untrusted: only chaser i's guidance commands it), and the recorder writes every
topic to MCAP."""

import math
import random
import threading
import time

import pytest
import rclpy
from episode_bags import info
from multi_agent_docking.core.episode import DockingEpisode, DockingEpisodeFile
from multi_agent_docking.core.evaluation import evaluate
from multi_agent_docking.core.lqr import LqrController
from multi_agent_docking.graph import DockingGraph
from multi_agent_docking.ros import topics as T
from multi_agent_docking.ros.messages import command_msg
from spacegnc_util.ros.topics import publisher

SEED = 6     # the LQR docks all three at 60.8 s: time for the saboteur's discovery


def _inject_bad_commands(domain_id: int, stop: threading.Event) -> None:
    """NaN commands and a valid command with a future stamp, on chaser 0's command topic."""
    context = rclpy.Context()
    rclpy.init(context=context, domain_id=domain_id)
    node = rclpy.create_node('saboteur', context=context)
    pub = publisher(node, T.command(0))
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
    assert rejected.get('untrusted', 0) >= 2 and set(rejected) == {'untrusted'}
    (expected,) = evaluate(LqrController(episode.task), [SEED], episode.task, episode.comm)
    assert {k: row[k] for k in ('seed', 'success', 'cause', 'inter_collision')} == {
        k: expected[k] for k in ('seed', 'success', 'cause', 'inter_collision')}
    for key in ('min_distance', 'fuel_0', 'fuel_1', 'fuel_2'):
        assert row[key] == pytest.approx(expected[key], rel=1e-9)
    topics = {t.name: t.count for t in info(tmp_path / 'bag').topics}
    assert row['success'] and topics.get(T.chaser_state(0).resolved(), 0) >= 10 * 60
    assert topics.get(T.heard(1, 2).resolved(), 0) >= 60
    assert topics.get(T.command(2).resolved(), 0) >= 60
