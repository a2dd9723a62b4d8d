"""Paper 002's Table 3 from campaign folders: success per locked joint per guidance, Wilson 95 %.

Reads ``ROOT/<guidance>/joint_<j>/results.csv`` (``spacegnc mc joint_failure --set
'locks=[{joint: j}]' --guidance G --out ROOT/G/joint_j``) and, where there is one,
``ROOT/reach/joint_<j>.csv`` (:mod:`.joint_failure_reach`, the same seeds): success among
the runs whose goal is reachable with the joint locked. Prints a markdown table; with
``--quadrants`` also the success by the grasp point's quadrant on the target face, and with
``--figures DIR`` the paper's Figs. 4-7 (one PNG per joint, a panel per guidance).

    python -m monte_carlo.joint_failure_table results/joint_failure \\
        --guidance classical classical_aware ppo ppo_aware --quadrants --figures figures
"""

from __future__ import annotations

import argparse
import csv
import sys
from pathlib import Path

import numpy as np

from .core.statistics import Rate, success_rate
from .figures import plot_grasp_quadrants

#: Our servicer's joints (URDF ``servicer_7dof``), base to tip: what each one is.
JOINT_TYPES = ('shoulder yaw (z)', 'shoulder pitch (y)', 'upper-arm roll (x)',
               'elbow pitch (y)', 'wrist roll (x)', 'wrist pitch (y)', 'wrist roll (x)')
#: Paper 002 Table 3 (a) / (b) / (c), % ('-': not tested).
PAPER = ('62 / 53 / 67', '9 / 0 / -', '13 / 14 / -', '0 / 0 / -', '42 / 33 / 38',
         '58 / 72 / 74', '54 / 66 / 56')


def _runs(path: Path) -> dict[int, dict[str, str]]:
    """A campaign's (or the reach check's) CSV rows by run ({} where there is none)."""
    if not path.is_file():
        return {}
    with path.open(newline='') as stream:
        return {int(row['run']): row for row in csv.DictReader(stream)}


def _successes(root: Path, guidance: str, joint: int) -> dict[int, bool]:
    runs = _runs(root / guidance / f'joint_{joint}' / 'results.csv')
    return {run: row['success'] == 'True' for run, row in runs.items()}


def _reachable(root: Path, joint: int) -> dict[int, bool]:
    runs = _runs(root / 'reach' / f'joint_{joint}.csv')
    return {run: row['reachable'] == 'True' for run, row in runs.items()}


def quadrant(y: float, z: float) -> int:
    """The quadrant (1-4, counter-clockwise from +y +z) of the target face that a grasp point
    (target-frame y, z) falls in, as paper 002's Figs. 4-7 number them."""
    if z >= 0:
        return 1 if y >= 0 else 2
    return 3 if y < 0 else 4


def grasps(root: Path, guidance: str, joint: int) -> tuple[np.ndarray, np.ndarray]:
    """``(points (n, 2), success (n,))``: each run's grasp point on the face and its outcome."""
    runs = _runs(root / guidance / f'joint_{joint}' / 'results.csv').values()
    points = np.array([(float(r['grasp_y']), float(r['grasp_z'])) for r in runs]).reshape(-1, 2)
    return points, np.array([r['success'] == 'True' for r in runs], dtype=bool)


def quadrant_rates(points: np.ndarray, success: np.ndarray) -> list[Rate]:
    """Success in each quadrant of the face, 1 to 4."""
    where = np.array([quadrant(y, z) for y, z in points], dtype=int)
    return [success_rate(int(success[where == q].sum()), int((where == q).sum()))
            for q in range(1, 5)]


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
        reach = _reachable(root, j)
        cells = [str(j), JOINT_TYPES[j - 1], PAPER[j - 1],
                 _cell(success_rate(sum(reach.values()), len(reach))) if reach else '–']
        for guidance in guidances:
            rows = _successes(root, guidance, j)
            cells.append(_cell(success_rate(sum(rows.values()), len(rows))))
            among = [ok for run, ok in rows.items() if reach.get(run)]
            cells.append(_cell(success_rate(sum(among), len(among))) if reach and rows
                         else '–')
        lines.append('| ' + ' | '.join(cells) + ' |')
    return '\n'.join(lines)


def quadrant_table(root: Path, guidances: list[str]) -> str:
    """Success by the grasp point's quadrant, per joint and guidance that has runs."""
    lines = ['| joint | guidance | Q1 (+y +z) | Q2 (−y +z) | Q3 (−y −z) | Q4 (+y −z) |',
             '|---|---|---|---|---|---|']
    for j in range(1, 8):
        for guidance in guidances:
            points, success = grasps(root, guidance, j)
            if len(points):
                cells = [_cell(rate) for rate in quadrant_rates(points, success)]
                lines.append(f'| {j} | {guidance} | ' + ' | '.join(cells) + ' |')
    return '\n'.join(lines)


def write_figures(root: Path, guidances: list[str], out: Path) -> list[Path]:
    """Paper 002's Figs. 4-7: per joint, one panel per guidance of the grasp points on the
    target face, marked by outcome, with each quadrant's success."""
    written = []
    for j in range(1, 8):
        panels = {}
        for guidance in guidances:
            points, success = grasps(root, guidance, j)
            if len(points):
                panels[guidance] = (points, success, quadrant_rates(points, success))
        if panels:
            written.append(plot_grasp_quadrants(
                panels, out / f'joint_{j}_quadrants.png',
                f'joint {j} locked: {JOINT_TYPES[j - 1]}'))
    return written


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog='python -m monte_carlo.joint_failure_table',
                                     description=__doc__.splitlines()[0])
    parser.add_argument('root', type=Path, help='the folder of the campaign folders')
    parser.add_argument('--guidance', nargs='+', required=True, help='its subfolders, in order')
    parser.add_argument('--quadrants', action='store_true',
                        help='also the success by grasp quadrant (paper 002 Figs. 4-7)')
    parser.add_argument('--figures', type=Path, default=None,
                        help='write joint_<j>_quadrants.png here (paper 002 Figs. 4-7)')
    args = parser.parse_args(argv)
    print(table(args.root, args.guidance))
    if args.quadrants:
        print()
        print(quadrant_table(args.root, args.guidance))
    for path in write_figures(args.root, args.guidance, args.figures) if args.figures else ():
        print(f'wrote {path}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
