"""Message fuzzing of a running lockstep graph: the long run of ``RELIABILITY.md``'s promise.

A client on the graph's domain sends ``--messages-per-topic`` fuzzed messages (seeded) to every
topic a node of the graph subscribes to, plus a flood of 1000 in under a second on each, while
the episode runs; then the same number to each gated node's parser in process. It prints the
machine, what it sent, what each node counted by kind (against what it should have), each
node's log lines and memory before and after, the wall time, and exits 1 if any property
failed (a node died, a count is off, a log or the memory grew, the episode is not the
in-process one to 1e-9). The generators, the expected counts and the checks are
``tests/fuzz.py``'s (``tests/test_graph_fuzz.py`` runs a short sample of the same in CI).

    source ros2_ws/install/setup.bash && SPACEGNC_DOMAIN_IDS=160-170 \\
        .venv/bin/python benchmarks/fuzz_graph.py --graph motion_sync --messages-per-topic 10000
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from pathlib import Path

from machine import describe

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / 'tests'))
os.environ.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')

from fuzz import GRAPHS, Options  # noqa: E402  (tests/ is on the path only now)

#: Sim seconds of episode per 1000 messages a topic, and the least: the fuzz must end before the
#: episode does (measured on 2 shared cores: some 600 messages a second get through; meanwhile
#: the motion graph runs at about real time, the docking plant at 5-20 control steps a second).
DURATION_PER_1000 = {'motion_sync': 60.0, 'docking': 600.0}
MIN_DURATION = 60.0


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--graph', choices=sorted(GRAPHS), default='motion_sync')
    parser.add_argument('--messages-per-topic', type=int, default=10_000)
    parser.add_argument('--seed', type=int, default=0)
    parser.add_argument('--time-limit', type=float, default=1800.0,
                        help='wall seconds of fuzzing at most (default 1800)')
    parser.add_argument('--duration', type=float, default=0.0,
                        help='sim seconds of episode (default: enough for the messages)')
    parser.add_argument('--no-floods', action='store_true', help='no flood on every topic')
    parser.add_argument('--out', default='', help='folder for the node logs (default: a temp)')
    args = parser.parse_args(argv)
    if args.messages_per_topic < 1 or args.time_limit <= 0:
        parser.error('--messages-per-topic and --time-limit must be positive')
    duration = args.duration or max(
        MIN_DURATION, DURATION_PER_1000[args.graph] * args.messages_per_topic / 1000)
    duration = round(duration / 0.3) * 0.3 if args.graph == 'motion_sync' else round(duration)
    options = Options(seed=args.seed, per_topic=args.messages_per_topic,
                      floods=() if args.no_floods else None, duration=duration,
                      time_limit=args.time_limit)
    out = Path(args.out or tempfile.mkdtemp(prefix='fuzz_graph_'))
    print(describe())
    print(f'fuzzing {args.graph}: {args.messages_per_topic} messages a topic, seed {args.seed}, '
          f'episode {duration:g} s, logs in {out}', flush=True)
    started = time.monotonic()
    report = GRAPHS[args.graph](out, options)
    for line in report.lines():
        print(line)
    print(f'wall time: {time.monotonic() - started:.1f} s')
    return 1 if report.failures else 0


if __name__ == '__main__':
    sys.exit(main())
