"""Paper 002's table from campaign folders: rates with Wilson intervals, and of the reachable."""

from monte_carlo.joint_failure_reach import goal_reachable
from monte_carlo.joint_failure_table import table


def _csv(path, header, rows):
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text('\n'.join([header, *rows]) + '\n')


def test_the_table_counts_successes_and_those_among_the_reachable_runs(tmp_path):
    _csv(tmp_path / 'classical_aware' / 'joint_2' / 'results.csv', 'run,success',
         ['0,True', '1,False', '2,True', '3,False'])
    _csv(tmp_path / 'reach' / 'joint_2.csv', 'run,reachable', ['0,True', '1,False', '2,True',
                                                               '3,True'])
    text = table(tmp_path, ['classical_aware'])
    row = next(line for line in text.splitlines() if line.startswith('| 2 |'))
    assert 'shoulder pitch (y)' in row and '9 / 0 / -' in row
    assert '3/4 = 75 % (30–95)' in row              # reachable
    assert '2/4 = 50 % (15–85)' in row              # all runs
    assert '2/3 = 67 % (21–94)' in row              # of the reachable
    assert text.splitlines()[-1].startswith('| 7 |') and '–' in text.splitlines()[-1]


def test_a_goal_is_reachable_with_joint_1_locked_and_not_with_the_elbow_locked():
    import numpy as np
    from episode_loop.tasks.motion_sync import MotionSyncScenario
    from space_manipulator_dynamics.core.plant import JointLock
    rng = np.random.default_rng(0)
    ok, errors = goal_reachable(MotionSyncScenario(locks=(JointLock(1),)), rng, restarts=2)
    assert ok and max(errors) < 1e-6
    ok, errors = goal_reachable(MotionSyncScenario(locks=(JointLock(4),)), rng, restarts=2)
    assert not ok            # the elbow fixes the shoulder-wrist distance (measured: 0/10)


def test_grasp_points_are_counted_by_quadrant_and_drawn(tmp_path):
    from monte_carlo.joint_failure_table import quadrant, quadrant_table, write_figures
    assert [quadrant(0.1, 0.2), quadrant(-0.1, 0.2), quadrant(-0.1, -0.2),
            quadrant(0.1, -0.2)] == [1, 2, 3, 4]
    _csv(tmp_path / 'ppo' / 'joint_5' / 'results.csv', 'run,success,grasp_y,grasp_z',
         ['0,True,0.1,0.1', '1,False,0.2,0.1', '2,True,-0.1,0.3', '3,False,0.1,-0.2'])
    row = next(line for line in quadrant_table(tmp_path, ['ppo', 'classical']).splitlines()
               if line.startswith('| 5 |'))
    assert row.split(' | ')[1:] == ['ppo', '1/2 = 50 % (9–91)', '1/1 = 100 % (21–100)', '–',
                                    '0/1 = 0 % (0–79) |']
    written = write_figures(tmp_path, ['ppo', 'classical'], tmp_path / 'figures')
    assert [p.name for p in written] == ['joint_5_quadrants.png']
    assert written[0].read_bytes()[:8] == b'\x89PNG\r\n\x1a\n'
