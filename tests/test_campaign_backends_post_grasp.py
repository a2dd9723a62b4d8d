"""Paper 001's residual-spin case on the ROS backend gives the in-process rows (lockstep), the
ball joint's columns included, and records its first run to MCAP."""

import pytest
from monte_carlo.campaign import Options, load_campaign, run_campaign
from monte_carlo.core.results import read_rows

EXACT = ('run', 'seed', 'success', 'cause', 'mass', 'payload_kind', 'residual_spin_deg')
CLOSE = ('final_along', 'final_across', 'final_attitude_deg', 'final_ee_attitude_deg',
         'max_joint_angle_deg', 'final_joint_angle_deg', 'min_singular_value')


def test_the_ros_backend_gives_the_in_process_rows_on_the_ball_joint(tmp_path):
    campaign = load_campaign('post_grasp_spin', seed=5, values={'duration': 6.0})
    run_campaign(campaign, tmp_path / 'inproc', Options(runs=2, workers=1, progress=False))
    rate = run_campaign(campaign, tmp_path / 'ros', Options(runs=2, backend='ros', workers=1,
                                                            record=1, progress=False))
    assert rate.n == 2
    reference = sorted(read_rows(tmp_path / 'inproc' / 'results.csv'), key=lambda r: r['run'])
    rows = sorted(read_rows(tmp_path / 'ros' / 'results.csv'), key=lambda r: r['run'])
    assert len(rows) == len(reference) == 2
    for row, expected in zip(rows, reference, strict=True):
        assert {k: row[k] for k in EXACT} == {k: expected[k] for k in EXACT}
        for key in CLOSE:
            assert float(row[key]) == pytest.approx(float(expected[key]), abs=1e-9), key
        assert float(row['max_joint_angle_deg']) > 0.0
    bag = tmp_path / 'ros' / 'runs' / 'run_00000' / 'bag'
    assert (bag / 'metadata.yaml').is_file() and list(bag.glob('*.mcap'))
    assert 'servicer/payload/odom' in (bag / 'metadata.yaml').read_text()
