"""The docking campaign's run configuration: overrides and ``comm: perfect`` resolve."""

from multi_agent_docking.campaign import run_config


def test_perfect_comm_and_overrides_resolve():
    config = run_config({'comm': 'perfect', 'task': {'speed_range': 0.001}, 'spin_deg': 0.0})
    assert config.comm.position_sigma == 0.0 and config.task.speed_range == 0.001
    assert config.task.spin_range_deg == 0.0
    assert config.heard_filter and not run_config({'heard_filter': False}).heard_filter
