"""The local pool outlives its workers: a worker that dies costs its batch alone, redone on a new
worker; a batch that kills every worker it lands on is given up as failed rows; no row twice."""

from __future__ import annotations

import os
import signal
from dataclasses import dataclass
from pathlib import Path

import pytest
from monte_carlo import workers


@dataclass(frozen=True)
class Spec:
    """What the pool and ``execute`` read of a RunSpec."""

    index: int


class DyingSystem:
    """Run ``once`` kills its worker the first time, run ``always`` every time."""

    def __init__(self, marks: Path, once: int, always: int) -> None:
        self.marks, self.once, self.always = marks, once, always

    def run_batch(self, runs: list[Spec]):
        for spec in runs:
            mark = self.marks / f'{spec.index}.{os.getpid()}'
            mark.touch()                          # who ran what: one mark per attempt
            first = len(list(self.marks.glob(f'{spec.index}.*'))) == 1
            if spec.index == self.always or (spec.index == self.once and first):
                os.kill(os.getpid(), signal.SIGKILL)
            yield {'run': spec.index, 'success': True, 'cause': '', 'pid': os.getpid()}


@pytest.fixture
def dying(monkeypatch, tmp_path) -> DyingSystem:
    system = DyingSystem(tmp_path, once=1, always=3)
    # Forked workers inherit the patch: no entry point needed.
    monkeypatch.setattr(workers, 'get_system', lambda name: system)
    return system


def test_a_killed_worker_costs_its_batch_alone_which_is_redone(dying, capfd):
    batches = [[Spec(i)] for i in range(6)]
    rows = [row for batch in workers.LocalPool('dying', 2, retries=2).run(batches)
            for row in batch]
    assert sorted(row['run'] for row in rows) == list(range(6))      # each once
    by_run = {row['run']: row for row in rows}
    assert by_run[1]['success'] is True                # redone on a new worker
    assert len(list(dying.marks.glob('1.*'))) == 2
    lost = by_run[3]
    assert lost['success'] is False and lost['cause'] == 'error'
    assert 'killed by SIGKILL' in lost['traceback'] and '3 workers died' in lost['traceback']
    assert len(list(dying.marks.glob('3.*'))) == 3     # first try and two retries
    for index in (0, 2, 4, 5):                         # the others ran once
        assert len(list(dying.marks.glob(f'{index}.*'))) == 1
    err = capfd.readouterr().err
    assert 'killed by SIGKILL during run(s) 1: redoing them' in err
    assert 'during run(s) 3 (3 workers lost on them): given up as failed' in err


def test_the_pool_leaves_no_worker_behind(dying):
    pool = workers.LocalPool('dying', 2)
    rows = pool.run([[Spec(0)], [Spec(2)], [Spec(4)]])
    pids = {row['pid'] for batch in rows for row in batch}
    assert pids
    for pid in pids:
        with pytest.raises(ProcessLookupError):
            os.kill(pid, 0)


def test_a_redone_run_starts_from_an_empty_run_folder(tmp_path):
    """What a killed attempt left in ``runs/run_<i>/`` (a bag the recorder would refuse to
    write over, a stale result) goes before the run is redone."""
    from monte_carlo.campaign import load_campaign
    from monte_carlo.core.scenario_file import run_spec
    from monte_carlo.motion_sync_system import SYSTEM

    run_dir = tmp_path / 'runs' / 'run_00000'
    (run_dir / 'bag').mkdir(parents=True)
    (run_dir / 'bag' / 'bag_0.mcap').write_bytes(b'\x89MCAP0\r\n')
    (run_dir / 'result.json').write_text('{}')
    campaign = load_campaign('motion_sync', values={'duration': 3.0})
    (row,) = SYSTEM.run_batch([run_spec(campaign, 0, run_dir=str(run_dir))])
    assert row['run'] == 0
    assert sorted(p.name for p in run_dir.iterdir()) == ['scenario.yaml']
