"""The house rule of ARCHITECTURE.md, made mechanical: a package imports only from lower floors.

Every import in every module of every package (``src/<pkg>/<pkg>/**/*.py``, lazy imports inside
functions included) is read with :mod:`ast`; an import of a package on the same floor is allowed
only where it makes no circle. The floors are the table of ARCHITECTURE.md; a package missing
from it fails the test, so a new package has to take its place in the house.
"""

from pathlib import Path

from imports import top_level_imports

REPO = Path(__file__).resolve().parents[1]

FLOORS = {
    'spacegnc_util': 1,
    'space_manipulator_dynamics': 2,
    'target_sim': 2,
    'navigation': 2,
    'ctc_controller': 2,
    'episode_loop': 3,
    'drl_guidance': 4,
    'multi_agent_docking': 4,
    'monte_carlo': 5,
    'episode_bags': 5,
    'spacegnc': 6,
}


def packages() -> list[str]:
    return sorted(path.parent.name for path in REPO.glob('src/*/package.xml'))


def imports_between_packages() -> dict[tuple[str, str], list[str]]:
    """``(importer, imported) -> ['file:line', ...]`` over all package modules."""
    names = set(packages())
    found: dict[tuple[str, str], list[str]] = {}
    for package in names:
        for path in sorted((REPO / 'src' / package / package).rglob('*.py')):
            for top, line in top_level_imports(path):
                if top in names and top != package:
                    where = f'{path.relative_to(REPO)}:{line}'
                    found.setdefault((package, top), []).append(where)
    return found


def test_every_package_has_a_floor():
    assert set(packages()) == set(FLOORS)


def test_no_package_imports_from_a_higher_floor():
    upward = [f'{a} (floor {FLOORS[a]}) imports {b} (floor {FLOORS[b]}): {where[0]}'
              for (a, b), where in imports_between_packages().items() if FLOORS[b] > FLOORS[a]]
    assert not upward, '\n'.join(upward)


def test_no_import_circle_between_packages():
    edges = imports_between_packages()
    graph: dict[str, set[str]] = {}
    for a, b in edges:
        graph.setdefault(a, set()).add(b)

    def reaches(start: str, goal: str, seen: set[str]) -> bool:
        for nxt in graph.get(start, ()):
            if nxt == goal or (nxt not in seen and reaches(nxt, goal, seen | {nxt})):
                return True
        return False

    circles = sorted(f'{a} <-> {b}: {where[0]}' for (a, b), where in edges.items()
                     if reaches(b, a, {b}))
    assert not circles, '\n'.join(circles)
