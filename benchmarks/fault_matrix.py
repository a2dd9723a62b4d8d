"""Fault matrix: SIGKILL each node of the episode graph at a random tick, in lockstep and realtime.

Every trial is one recorded near-goal episode (``tests/episodes.py``) with one node SIGKILLed
once ``/clock`` reaches a tick drawn from ``--seed`` (0.5-3.5 s), checked by ``tests/faults.py``:
the launcher names the node and the exit code is 3, the monitor reports ``lost_node:<name>``,
in realtime the plant is in its safe hold within 3 ticks of the last effort (a node on the effort
path), no process is left and nothing the nodes held in ``/dev/shm`` (participant segments,
locks still held), the bag reads. Prints one row per node and mode (trials, passes, failures
with their causes, wall time) and exits 1 on any failure. The CI runs a seeded sample of it
(``tests/test_graph_faults.py``). Realtime runs under SCHED_FIFO where allowed (``--rt-priority``,
default 50; 0 for none: then a missed deadline may put the plant in its hold before the kill).

    source ros2_ws/install/setup.bash && SPACEGNC_DOMAIN_IDS=180-200 \\
        .venv/bin/python benchmarks/fault_matrix.py --repeats 20
"""

from __future__ import annotations

import argparse
import shutil
import statistics
import sys
import tempfile
import time
from collections import Counter
from datetime import datetime
from pathlib import Path

from machine import describe

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / 'tests'))
from faults import MODES, NODES, Trial, fifo_priority, kill_tick, run_trial  # noqa: E402


def choices(text: str, allowed: tuple[str, ...], name: str) -> list[str]:
    """``a,b`` (or ``all``) as a list of ``allowed`` values; exit 2 naming ``name`` otherwise."""
    picked = list(allowed) if text == 'all' else [x for x in text.split(',') if x]
    bad = [x for x in picked if x not in allowed]
    if bad or not picked:
        raise SystemExit(f'fault_matrix: error: {name}: {", ".join(bad) or "none"} not among '
                         f'{", ".join(allowed)}')
    return picked


def row(victim: str, mode: str, trials: list[Trial]) -> str:
    """One line of the table: trials, passes, failures by cause, safe holds, wall time."""
    failed = Counter(failure for trial in trials for failure in trial.failures)
    holds = [trial for trial in trials if trial.held_ticks is not None]
    walls = [trial.wall for trial in trials]
    text = (f'{victim:<16} {mode:<9} {len(trials):>6} {sum(t.passed for t in trials):>6} '
            f'{statistics.median(walls):>7.1f} {sum(walls):>8.0f}  ')
    if holds:
        after = [t for t in trials if t.held_ticks is not None and (t.hold_ms or 0) >= 0]
        text += (f'hold <= {max((t.held_ticks for t in after), default=0)} ticks, median '
                 f'{statistics.median([t.hold_ms or 0 for t in after] or [0]):.0f} ms after '
                 f'the kill' + (f', {len(holds) - len(after)} before it' if len(holds) > len(
                     after) else '') + '; ')
    return text + ('; '.join(f'{n} x {cause}' for cause, n in failed.most_common()) or 'ok')


def _seconds(value: float | None) -> str:
    return '-' if value is None else f'{value:.1f} s'


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--repeats', type=int, default=20, help='kills per node and mode')
    parser.add_argument('--modes', default='lockstep,realtime', help='lockstep,realtime')
    parser.add_argument('--nodes', default='all', help=f'all, or some of {",".join(NODES)}')
    parser.add_argument('--seed', type=int, default=0, help='draws the kill ticks')
    parser.add_argument('--rt-priority', type=int, default=50,
                        help='SCHED_FIFO priority of realtime runs where allowed (0: none)')
    parser.add_argument('--keep', action='store_true',
                        help='keep every trial folder (default: the failed ones only)')
    args = parser.parse_args()
    if args.repeats < 1:
        raise SystemExit('fault_matrix: error: repeats: must be >= 1')
    modes = choices(args.modes, MODES, 'modes')
    nodes = choices(args.nodes, NODES, 'nodes')
    priority = fifo_priority(args.rt_priority) if args.rt_priority else 0
    out = Path(tempfile.mkdtemp(prefix='fault_matrix_'))
    print(f'machine: {describe()}; {datetime.now():%Y-%m-%d %H:%M}; seed {args.seed}, '
          f'{args.repeats} repeats, realtime SCHED_FIFO {priority or "off"}; trials in {out}',
          flush=True)
    start = time.monotonic()
    results: dict[tuple[str, str], list[Trial]] = {}
    for repeat in range(args.repeats):          # repeat outermost: a cut run covers every cell
        for mode in modes:
            for victim in nodes:
                tick = kill_tick(args.seed, victim, mode, repeat)
                run_dir = out / f'{victim}_{mode}_{repeat:02d}'
                trial = run_trial(victim, mode, tick, run_dir, rt_priority=priority)
                results.setdefault((victim, mode), []).append(trial)
                print(f'{repeat:>3} {victim:<16} {mode:<9} tick {tick:>3} '
                      f'{"pass" if trial.passed else "FAIL"} {trial.wall:5.1f} s  '
                      f'reported {_seconds(trial.reported_s)}  '
                      f'{"; ".join(filter(None, [trial.hold, *trial.failures]))}', flush=True)
                if trial.passed and not args.keep:
                    shutil.rmtree(run_dir, ignore_errors=True)
    print(f'\n{"node":<16} {"mode":<9} {"trials":>6} {"passes":>6} {"med s":>7} {"total s":>8}'
          '  safe hold; failures')
    for (victim, mode), trials in results.items():
        print(row(victim, mode, trials))
    failed = sum(not trial.passed for trials in results.values() for trial in trials)
    total = sum(len(trials) for trials in results.values())
    print(f'{total - failed}/{total} trials passed in {time.monotonic() - start:.0f} s'
          + (f'; failed trials kept in {out}' if failed else ''))
    return 1 if failed else 0


if __name__ == '__main__':
    sys.exit(main())
