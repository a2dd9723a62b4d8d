"""Soak: many consecutive ROS-backend runs in one campaign, the path users run overnight.

Runs ``spacegnc mc SCENARIO --backend ros --record`` (every run recorded, ``--runs`` runs of
``--duration`` s) as a child process while a sampler reads ``/proc`` every second: each graph
node's resident memory (by node and run, from its command line), and the processes left once a
run's row is written. The campaign dies with the soak (``die_with_parent``: a soak stopped by
SIGTERM left its campaign running its graphs on). Afterwards it checks, and prints with the
machine:

- every run has one row and none ended without a verdict (``no_verdict``/``timeout`` causes);
- no process of the campaign is left, nor a ``/dev/shm`` participant segment its nodes held,
  nor the claim of a domain they ran on (``<tmp>/spacegnc-domains``): what the sampler saw
  them hold, so that other graphs on the machine do not count;
- every bag reads complete (``episode_bags.info``);
- each node's peak RSS is flat: the median over the last tenth of the runs within 10 % of the
  median over runs 2-11 (after warm-up);
- the success column equals the in-process campaign's on the same seeds (run here after).

Exits 1 on any failed check. The CI's short samples of the same properties are
``tests/test_campaign_backends.py`` and ``tests/test_graph_faults.py``.

    source ros2_ws/install/setup.bash && .venv/bin/python benchmarks/soak.py --runs 100
"""

from __future__ import annotations

import argparse
import csv
import fcntl
import os
import re
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from collections import defaultdict
from dataclasses import dataclass, field
from functools import partial
from pathlib import Path

from episode_bags import info
from episode_loop.graph import shm_locks, shm_port
from machine import describe
from monte_carlo.workers import die_with_parent

#: A graph node's command line: its executable (``lib/<package>/<node>``), then ``--ros-args``
#: with the episode file in its run's folder.
NODE_RE = re.compile(r'/lib/\w+/(\w+) --ros-args')
RUN_RE = re.compile(r'run_(\d{5})')


def ancestors() -> set[int]:
    """This process and those above it: their command lines hold ``--out`` too."""
    pids, pid = set(), os.getpid()
    while pid > 1:
        pids.add(pid)
        try:
            pid = int(Path(f'/proc/{pid}/stat').read_text().rsplit(')', 1)[1].split()[1])
        except (OSError, ValueError, IndexError):
            break
    return pids


def command_line(pid: int) -> str:
    """``pid``'s command line, '' once it is gone."""
    try:
        return Path(f'/proc/{pid}/cmdline').read_bytes().replace(b'\0', b' ').decode()
    except OSError:
        return ''


def campaign_processes(out: Path) -> dict[int, tuple[str, int | None, int]]:
    """``pid -> (node name or 'campaign', run index or None, RSS kB)`` of every live process
    whose command line mentions ``out`` (the campaign, its workers and their graphs' nodes), the
    soak itself and its parents left out."""
    found, own = {}, ancestors()
    for entry in os.scandir('/proc'):
        if not entry.name.isdigit() or int(entry.name) in own:
            continue
        cmdline = command_line(int(entry.name))
        try:
            status = Path(entry.path, 'status').read_text()
        except OSError:
            continue
        if str(out) not in cmdline:
            continue
        rss = re.search(r'VmRSS:\s+(\d+)', status)
        node = NODE_RE.search(cmdline)
        run = RUN_RE.search(cmdline)
        found[int(entry.name)] = (node.group(1) if node else 'campaign',
                                  int(run.group(1)) if run else None,
                                  int(rss.group(1)) if rss else 0)
    return found


def sample(out: Path, seen: Seen, stop: threading.Event) -> None:
    """Keep each (node, run)'s peak RSS, the shared memory its nodes hold and the domains they
    run on, in ``seen``, until ``stop``."""
    while not stop.wait(1.0):
        for pid, (name, run, rss) in campaign_processes(out).items():
            if run is None or name == 'campaign':
                continue
            seen.peaks[name, run] = max(seen.peaks.get((name, run), 0), rss)
            seen.shm.update(shm_locks(pid))
            try:
                environ = Path(f'/proc/{pid}/environ').read_bytes().split(b'\0')
            except OSError:
                continue
            seen.domains.update(int(v.split(b'=')[1]) for v in environ
                                if v.startswith(b'ROS_DOMAIN_ID='))


@dataclass
class Seen:
    """What the sampler saw of the campaign's nodes."""

    peaks: dict[tuple[str, int], int] = field(default_factory=dict)
    shm: set[str] = field(default_factory=set)        # lock files in /dev/shm they held
    domains: set[int] = field(default_factory=set)


def shm_left(locks: set[str]) -> list[str]:
    """What of the nodes' shared memory is still there: a participant segment or its lock
    (port files are Fast DDS's cache of a port, kept after a clean exit too, by design)."""
    left = []
    for lock in locks:
        if shm_port(lock) is not None:
            continue
        left += [name for name in (lock, lock[:-3]) if (Path('/dev/shm') / name).exists()]
    return sorted(left)


def held_claims(domains: set[int]) -> set[str]:
    """Those of ``domains`` whose spacegnc claim some process holds now."""
    held = set()
    folder = Path(tempfile.gettempdir()) / 'spacegnc-domains'
    for lock in (folder / f'{d}.lock' for d in sorted(domains)):
        if not lock.exists():
            continue
        with lock.open('a') as stream:
            try:
                fcntl.flock(stream, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except OSError:
                held.add(lock.name)
    return held


def rows(out: Path) -> list[dict[str, str]]:
    with (out / 'results.csv').open() as stream:
        return list(csv.DictReader(stream))


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--runs', type=int, default=100)
    parser.add_argument('--duration', type=float, default=60.0)
    parser.add_argument('--scenario', default='motion_sync')
    parser.add_argument('--seed', type=int, default=0)
    parser.add_argument('--out', default='', help='campaign folder (default: a temp)')
    args = parser.parse_args(argv)
    out = Path(args.out or tempfile.mkdtemp(prefix='soak_')).resolve()
    spacegnc = Path(sys.executable).parent / 'spacegnc'
    common = [args.scenario, '--runs', str(args.runs), '--duration', str(args.duration),
              '--seed', str(args.seed)]
    print(describe())
    print(f'soak: {args.runs} ROS-backend runs of {args.duration:g} s ({args.scenario}, seed '
          f'{args.seed}), every run recorded, in {out}', flush=True)
    seen = Seen()
    stop = threading.Event()
    sampler = threading.Thread(target=sample, args=(out, seen, stop), daemon=True)
    start = time.monotonic()
    ros = subprocess.Popen([str(spacegnc), 'mc', *common, '--backend', 'ros', '--record',
                            '--out', str(out / 'ros')], stdout=subprocess.DEVNULL,
                           preexec_fn=partial(die_with_parent, os.getpid()))
    sampler.start()             # after the fork: no thread runs while the child is set up
    ros.wait()
    wall = time.monotonic() - start
    stop.set()
    sampler.join()
    failures = []
    if ros.returncode == 2:              # its input refused (the message above): nothing ran
        return 2
    if ros.returncode not in (0, 1):     # 1: some run failed its verdict, reported below
        failures.append(f'spacegnc mc exited {ros.returncode}')
    time.sleep(2.0)
    left = campaign_processes(out)
    if left:
        failures.append(f'{len(left)} processes left: {sorted(set(v[0] for v in left.values()))}')
        for pid in left:
            print(f'left: pid {pid}: {command_line(pid)[:300] or "(gone)"}')
    left_shm = shm_left(seen.shm)
    if left_shm:
        failures.append(f'{len(left_shm)} shared-memory files of its nodes left: {left_shm[:4]}')
    claims = held_claims(seen.domains)
    if claims:
        failures.append(f'claims of its domains held: {sorted(claims)}')
    ros_rows = rows(out / 'ros')
    hung = [r['run'] for r in ros_rows if r.get('cause') in ('no_verdict', 'timeout', 'error')]
    if len(ros_rows) != args.runs or hung:
        failures.append(f'{len(ros_rows)} rows of {args.runs}; without a verdict: {hung}')
    bags = sorted((out / 'ros' / 'runs').glob('run_*/bag'))
    unreadable = [b.parent.name for b in bags if not info(b).complete]
    if len(bags) != args.runs or unreadable:
        failures.append(f'{len(bags)} bags of {args.runs}; not complete: {unreadable}')
    print(f'{len(seen.domains)} domains, {len(seen.shm)} shared-memory locks held by its nodes')
    print(f'{args.runs} runs in {wall:.0f} s wall ({wall / args.runs:.1f} s a run), '
          f'{len(bags)} bags, {sum(b.stat().st_size for f in bags for b in f.iterdir()) / 1e6:.0f}'
          f' MB')
    by_node: dict[str, dict[int, int]] = defaultdict(dict)
    for (name, run), rss in seen.peaks.items():
        by_node[name][run] = rss
    tenth = max(1, args.runs // 10)
    print('node              peak RSS MB: runs 2-11 | last tenth | change')
    for name, series in sorted(by_node.items()):
        warm = [series[r] for r in range(1, 11) if r in series]
        last = [series[r] for r in range(args.runs - tenth, args.runs) if r in series]
        if not warm or not last:
            continue
        before, after = statistics.median(warm), statistics.median(last)
        change = after / before - 1.0
        print(f'{name:<17} {before / 1e3:8.1f} | {after / 1e3:8.1f} | {change:+.1%}')
        if abs(change) > 0.10:
            failures.append(f'{name}: peak RSS changed {change:+.1%} from warm-up to the end')
    inproc = subprocess.run([str(spacegnc), 'mc', *common, '--backend', 'inproc', '--out',
                             str(out / 'inproc')], stdout=subprocess.DEVNULL,
                            preexec_fn=partial(die_with_parent, os.getpid()))
    if inproc.returncode not in (0, 1):
        failures.append(f'the in-process campaign exited {inproc.returncode}')
    else:
        ros_success = {r['run']: r['success'] for r in ros_rows}
        in_success = {r['run']: r['success'] for r in rows(out / 'inproc')}
        differ = sorted(k for k in in_success if ros_success.get(k) != in_success[k])
        print(f'success: ros {sum(v == "True" for v in ros_success.values())}/{len(ros_success)}'
              f', in process {sum(v == "True" for v in in_success.values())}/{len(in_success)}'
              f'; runs that differ: {differ or "none"}')
        if differ:
            failures.append(f'success differs from in process on runs {differ}')
    for failure in failures:
        print('FAIL:', failure)
    print('soak: all checks passed' if not failures else f'soak: {len(failures)} checks failed')
    return 1 if failures else 0


if __name__ == '__main__':
    sys.exit(main())
