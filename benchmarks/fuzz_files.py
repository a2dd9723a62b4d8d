"""Input-file fuzzing: seeded mutants of scenario, episode, URDF, policy and bag files.

Each case mutates one good file from its seed (``tests/file_mutator.py``: a YAML value made
hostile, a key dropped or added, text cut or not UTF-8, an alias bomb, deep nesting, bytes
flipped, zeroed, cut or repeated, a policy's metadata under a recomputed digest, a pickle that
would run code) and hands it to its command: ``spacegnc mc``, a node by ``spacegnc run`` (its
own process), ``spacegnc bag info`` and ``repair``. A case passes when the command exits 2 with
one line naming the field or the file, or takes the file (exit 0, a node still running after
``--node-timeout`` s); no traceback, no other exit code, no ``--out`` left after exit 2, no
payload run. Prints each failure with its seed (``--replay KIND:SEED`` runs one again), then
counts per kind; exits 1 on any failure. The CI runs a seeded sample (``tests/test_file_fuzz.py``).

    source ros2_ws/install/setup.bash && SPACEGNC_DOMAIN_IDS=180-200 \\
        .venv/bin/python benchmarks/fuzz_files.py --cases 300
"""

from __future__ import annotations

import argparse
import shutil
import sys
import tempfile
import time
from collections import Counter
from datetime import datetime
from pathlib import Path

from machine import describe

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / 'tests'))
from file_mutator import KINDS, Case, run_case  # noqa: E402


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--cases', type=int, default=300, help='cases in all, kinds in turn')
    parser.add_argument('--kinds', default=','.join(KINDS), help=','.join(KINDS))
    parser.add_argument('--seed', type=int, default=0, help='the first case seed')
    parser.add_argument('--node-timeout', type=float, default=20.0,
                        help='s a node may run before it counts as having taken its file')
    parser.add_argument('--replay', metavar='KIND:SEED', help='run this one case and show it')
    args = parser.parse_args()
    kinds = [kind for kind in args.kinds.split(',') if kind]
    if args.replay:
        kind, _, seed = args.replay.partition(':')
        kinds, args.cases, args.seed = [kind], 1, int(seed)
    if not kinds or any(kind not in KINDS for kind in kinds) or args.cases < 1:
        raise SystemExit(f'fuzz_files: error: kinds: among {", ".join(KINDS)}; cases >= 1')
    work = Path(tempfile.mkdtemp(prefix='fuzz_files_'))
    print(f'machine: {describe()}; {datetime.now():%Y-%m-%d %H:%M}; {args.cases} cases from '
          f'seed {args.seed}; cases in {work}', flush=True)
    start = time.monotonic()
    done: dict[str, list[Case]] = {}
    outcomes: Counter[tuple[str, str]] = Counter()
    for i in range(args.cases):
        kind, seed = kinds[i % len(kinds)], args.seed + i
        case = run_case(kind, seed, work, args.node_timeout)
        done.setdefault(kind, []).append(case)
        outcomes[kind, str(case.code)] += 1
        if case.problem or args.replay:
            print(f'{"FAIL" if case.problem else "ok"} {kind}:{seed} {case.what} -> '
                  f'{case.target}: {case.problem or case.code}\n    '
                  + '\n    '.join(case.output.strip().splitlines()[-12:]), flush=True)
        else:
            shutil.rmtree(work / f'{kind}_{seed}', ignore_errors=True)
    print(f'\n{"kind":<9} {"cases":>5} {"failed":>6}  exit codes')
    for kind, cases in done.items():
        codes = ', '.join(f'{code}: {n}' for (k, code), n in sorted(outcomes.items()) if k == kind)
        print(f'{kind:<9} {len(cases):>5} {sum(bool(c.problem) for c in cases):>6}  {codes}')
    failed = sum(bool(c.problem) for cases in done.values() for c in cases)
    print(f'{args.cases - failed}/{args.cases} cases kept the promise in '
          f'{time.monotonic() - start:.0f} s')
    return 1 if failed else 0


if __name__ == '__main__':
    sys.exit(main())
