"""The docking episode as a ROS graph (``spacegnc launch docking``): separate node processes.

``docking_plant``, ``comm_link`` and one ``docking_guidance`` per chaser (each loading its own
actor file), and the ``recorder`` with ``--record``, all reading the ``docking`` section of one
episode file, on one ``ROS_DOMAIN_ID``. Process management (start, watch, stop, logs) is the
manipulator graph's :class:`episode_loop.graph.EpisodeGraph`; only the node list differs. The
plant writes the verdict row, which equals the in-process evaluation of the same seed.
"""

from __future__ import annotations

import argparse
import json
import time
from dataclasses import dataclass
from pathlib import Path
from typing import ClassVar

from episode_loop.graph import EpisodeGraph, GraphResult, launch_options, write_episode_file

from .core.config import N_AGENTS
from .core.episode import DockingEpisode, DockingEpisodeFile

PACKAGE = 'multi_agent_docking'


@dataclass
class DockingGraph(EpisodeGraph):
    """``setup`` is a :class:`~.core.episode.DockingEpisodeFile`; ``node_params`` may hold
    extra ``docking_plant`` parameters (``name:=value``)."""

    #: Every node but the recorder is on a control step's critical path.
    control_loop: ClassVar[tuple[str, ...]] = (
        'docking_plant', 'comm_link', *(f'docking_guidance_{i}' for i in range(N_AGENTS)))

    def run(self, timeout: float) -> GraphResult:
        """Run to the plant's verdict (or ``timeout`` wall seconds); always stops every node."""
        episode_file = write_episode_file(self.setup, self.run_dir)
        result_file = self.run_dir / 'result.json'
        result_file.unlink(missing_ok=True)
        start = time.monotonic()
        common = ['-p', f'episode_file:={episode_file}']
        try:
            if self.record is not None:       # first: it must see every message of step 0
                self._start('episode_bags', 'recorder', ['-p', f'output:={self.record}',
                                                        '-p', 'use_sim_time:=true'])
            self._start(PACKAGE, 'comm_link', common)
            for i in range(N_AGENTS):
                self._start(PACKAGE, 'docking_guidance',
                            [*common, '-p', f'agent:={i}', '-r',
                             f'__node:=docking_guidance_{i}'], label=f'docking_guidance_{i}')
            plant = [*common, '-p', f'result_file:={result_file}']
            if self.record is not None:
                plant += ['-p', 'recorder:=recorder']
            for assignment in self.node_params.get('docking_plant', ()):
                plant += ['-p', assignment]
            self._start(PACKAGE, 'docking_plant', plant)
            cause = self._wait(result_file, start + timeout)
        finally:
            self.stop()
        result = json.loads(result_file.read_text()) if result_file.is_file() else None
        return GraphResult(result, cause, self._logs(), time.monotonic() - start)


def launch(args: argparse.Namespace) -> int:
    """``spacegnc launch docking``: one episode of seed ``--seed`` with the shipped actors."""
    episode = DockingEpisode(seed=args.seed)
    out = Path(args.out)
    graph = DockingGraph(DockingEpisodeFile(episode), out, **launch_options(args))
    print(f'launching the docking graph (seed {args.seed}) on ROS_DOMAIN_ID {graph.domain_id}'
          f' ({N_AGENTS + 2} nodes{", recording" if args.record else ""}), logs in {out}')
    outcome = graph.run(timeout=args.timeout)
    if outcome.result is None:
        print(f'verdict: FAILURE (no verdict: {outcome.cause}); see the node logs in {out}')
        return 1
    row = outcome.result
    fuel = ', '.join(f'{row[f"fuel_{i}"]:.3f}' for i in range(N_AGENTS))
    print(f'{outcome.wall:.1f} s wall; min inter-agent distance {row["min_distance"]:.3f} m; '
          f'fuel {fuel} N s; rejected {row["rejected"] or "none"}')
    if row['success']:
        print(f'verdict: SUCCESS: all docked at {row["dock_time"]:.1f} s')
        return 0
    print(f'verdict: FAILURE ({row["cause"]})')
    return 1
