"""The docking campaign system on the ROS backend: each run the docking graph of separate
node processes on its own ROS_DOMAIN_ID, the same run as in process."""

import random

import pytest
from monte_carlo.core.scenario_file import parse_campaign, run_spec
from multi_agent_docking.campaign import SYSTEM


def test_a_campaign_run_on_the_ros_backend_is_the_in_process_run(tmp_path):
    """With the shipped actors, so each guidance node's heard-state filter and shield are the
    in-process ones."""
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
