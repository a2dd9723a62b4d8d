"""Paper 002's Table 3 from campaign folders: success per locked joint per guidance, Wilson 95 %.

Reads ``ROOT/<guidance>/joint_<j>/results.csv`` (``spacegnc mc joint_failure --set
'locks=[{joint: j}]' --guidance G --out ROOT/G/joint_j``) and, where there is one,
``ROOT/reach/joint_<j>.csv`` (:mod:`.joint_failure_reach`, the same seeds): success among
the runs whose goal is reachable with the joint locked. Prints a markdown table.

    python -m monte_carlo.joint_failure_table results/joint_failure \\
        --guidance classical classical_aware ppo ppo_aware
"""

from __future__ import annotations

import argparse
import csv
import sys
from pathlib import Path

from .core.statistics import Rate, success_rate

#: Our servicer's joints (URDF ``servicer_7dof``), base to tip: what each one is.
JOINT_TYPES = ('shoulder yaw (z)', 'shoulder pitch (y)', 'upper-arm roll (x)',
               'elbow pitch (y)', 'wrist roll (x)', 'wrist pitch (y)', 'wrist roll (x)')
#: Paper 002 Table 3 (a) / (b) / (c), % ('-': not tested).
PAPER = ('62 / 53 / 67', '9 / 0 / -', '13 / 14 / -', '0 / 0 / -', '42 / 33 / 38',
         '58 / 72 / 74', '54 / 66 / 56')


def _rows(path: Path) -> dict[int, bool]:
    if not path.is_file():
        return {}
    with path.open(newline='') as stream:
        return {int(r['run']): r['success'] == 'True' for r in csv.DictReader(stream)}


def _reachable(path: Path) -> dict[int, bool]:
    if not path.is_file():
        return {}
    with path.open(newline='') as stream:
        return {int(r['run']): r['reachable'] == 'True' for r in csv.DictReader(stream)}


def _cell(rate: Rate) -> str:
    if not rate.n:
        return '–'
    return (f'{rate.successes}/{rate.n} = {100 * rate.value:.0f} % '
            f'({100 * rate.low:.0f}–{100 * rate.high:.0f})')


def table(root: Path, guidances: list[str]) -> str:
    head = ['joint', 'type', 'paper (a)/(b)/(c) %', 'reachable']
    for guidance in guidances:
        head += [guidance, f'{guidance} of reachable']
    lines = ['| ' + ' | '.join(head) + ' |', '|' + '---|' * len(head)]
    for j in range(1, 8):
        reach = _reachable(root / 'reach' / f'joint_{j}.csv')
        cells = [str(j), JOINT_TYPES[j - 1], PAPER[j - 1],
                 _cell(success_rate(sum(reach.values()), len(reach))) if reach else '–']
        for guidance in guidances:
            rows = _rows(root / guidance / f'joint_{j}' / 'results.csv')
            cells.append(_cell(success_rate(sum(rows.values()), len(rows))))
            among = [ok for run, ok in rows.items() if reach.get(run)]
            cells.append(_cell(success_rate(sum(among), len(among))) if reach and rows
                         else '–')
        lines.append('| ' + ' | '.join(cells) + ' |')
    return '\n'.join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog='python -m monte_carlo.joint_failure_table',
                                     description=__doc__.splitlines()[0])
    parser.add_argument('root', type=Path, help='the folder of the campaign folders')
    parser.add_argument('--guidance', nargs='+', required=True, help='its subfolders, in order')
    args = parser.parse_args(argv)
    print(table(args.root, args.guidance))
    return 0


if __name__ == '__main__':
    sys.exit(main())
