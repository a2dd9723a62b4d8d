"""The same campaign on the ROS backend (each run a graph of node processes) and on a local Ray
instance gives the in-process rows; a Ray worker killed mid-task costs only that task."""

import os
import signal
import threading
import time
from pathlib import Path

import pytest
import ray
from monte_carlo.campaign import Options, load_campaign, run_campaign
from monte_carlo.core.results import read_rows

#: Columns that must agree to the last digit / to 1e-9 between backends.
EXACT = ('run', 'seed', 'success', 'cause', 'first_entry', 'longest_inside', 'omega_trg_deg',
         'grasp_radius')
CLOSE = ('final_along', 'final_across', 'final_attitude_deg', 'min_singular_value')


@pytest.fixture(scope='module')
def campaign():
    """24 s episodes with a 4 s hold, so that the runs have a success and an entry to agree on
    (a whole number of 0.3 s guidance steps: the in-process episode ends on a step, the
    graph's on the duration)."""
    return load_campaign('motion_sync', seed=3, values={'duration': 24.0,
                                                        'thresholds': {'hold_time': 4.0}})


@pytest.fixture(scope='module')
def in_process(campaign, tmp_path_factory):
    out = tmp_path_factory.mktemp('inproc')
    run_campaign(campaign, out, Options(runs=2, workers=2, progress=False))
    return read_rows(out / 'results.csv')


def assert_same_rows(rows, reference):
    rows = sorted(rows, key=lambda row: int(row['run']))
    assert len(rows) == len(reference)
    for row, expected in zip(rows, sorted(reference, key=lambda r: int(r['run'])), strict=True):
        assert {k: row[k] for k in EXACT} == {k: expected[k] for k in EXACT}
        for key in CLOSE:
            assert float(row[key]) == pytest.approx(float(expected[key]), abs=1e-9)


def test_the_ros_backend_gives_the_in_process_rows_and_records_the_first_run(
        campaign, in_process, tmp_path):
    assert any(row['success'] == 'True' for row in in_process)
    rate = run_campaign(campaign, tmp_path, Options(runs=2, backend='ros', workers=1,
                                                    record=1, progress=False))
    assert rate.n == 2
    assert_same_rows(read_rows(tmp_path / 'results.csv'), in_process)
    bag = tmp_path / 'runs' / 'run_00000' / 'bag'
    assert (bag / 'metadata.yaml').is_file() and list(bag.glob('*.mcap'))
    assert not (tmp_path / 'runs' / 'run_00001' / 'bag').exists()
    assert (tmp_path / 'runs' / 'run_00001' / 'plant_sim.log').is_file()


@pytest.fixture(scope='module')
def local_ray():
    """A local Ray instance of 2 CPUs (about 3 s to start here)."""
    ray.init(num_cpus=2, include_dashboard=False, _node_ip_address='127.0.0.1',
             log_to_driver=False)
    try:
        yield
    finally:
        ray.shutdown()


def test_a_local_ray_instance_runs_the_same_campaign(campaign, in_process, local_ray, tmp_path):
    run_campaign(campaign, tmp_path, Options(runs=2, ray='auto', progress=False))
    assert_same_rows(read_rows(tmp_path / 'results.csv'), in_process)


def _ray_tasks() -> list[int]:
    """Pids of the Ray workers running a campaign task now (process title ``ray::execute``)."""
    pids = []
    for entry in Path('/proc').iterdir():
        try:
            if entry.name.isdigit() and (entry / 'cmdline').read_bytes().startswith(
                    b'ray::execute'):
                pids.append(int(entry.name))
        except OSError:
            continue
    return pids


def test_a_killed_ray_worker_costs_only_its_task_which_ray_retries(local_ray, tmp_path):
    """SIGKILL the Ray worker of one task mid-run: Ray retries it (``max_retries``), the
    campaign finishes every run once (before: retried by Ray's default too, but a task that
    ran out of retries raised WorkerCrashedError out of the campaign, a traceback)."""
    out = tmp_path / 'out'
    killed: list[int] = []

    def kill_one_task() -> None:
        deadline = time.monotonic() + 120
        while not (out / 'results.csv').is_file() or not read_rows(out / 'results.csv'):
            if time.monotonic() > deadline:
                return
            time.sleep(0.05)
        time.sleep(0.5)                              # the next tasks under way (~3 s each)
        while not killed and time.monotonic() < deadline:
            for pid in _ray_tasks()[:1]:
                os.kill(pid, signal.SIGKILL)
                killed.append(pid)
            time.sleep(0.05)

    killer = threading.Thread(target=kill_one_task, daemon=True)
    killer.start()
    campaign = load_campaign('motion_sync', seed=3, values={'duration': 240.0})
    run_campaign(campaign, out, Options(runs=6, ray='auto', progress=False, report=False))
    killer.join(timeout=10)
    assert killed, 'no Ray task was found to kill'
    rows = read_rows(out / 'results.csv')
    assert sorted(int(row['run']) for row in rows) == list(range(6))     # each once
    assert not any(row['cause'] == 'error' for row in rows)
