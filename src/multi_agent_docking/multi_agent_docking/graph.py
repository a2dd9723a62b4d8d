"""The docking episode as a ROS graph (``spacegnc launch docking``): separate node processes.

``docking_plant``, ``comm_link`` and one ``docking_guidance`` per chaser (each loading its own
actor file), and the ``recorder`` with ``--record``, all reading the ``docking`` section of one
episode file, on one ``ROS_DOMAIN_ID``. Process management (start, watch, stop, logs) is the
manipulator graph's :class:`episode_loop.graph.EpisodeGraph`; only the node table differs
(:data:`DOCKING_GRAPH`). The plant writes the verdict row, which equals the in-process evaluation
of the same seed.
"""

from __future__ import annotations

import argparse
from dataclasses import dataclass
from pathlib import Path
from typing import ClassVar

from episode_loop.graph import EpisodeGraph, launch_options
from episode_loop.graph_nodes import (
    EPISODE_FILE,
    RECORDER,
    RESULT_FILE,
    IfRecording,
    NodeSpec,
)

from .core.config import N_AGENTS
from .core.episode import DockingEpisode, DockingEpisodeFile

PACKAGE = 'multi_agent_docking'

#: The docking episode's nodes, in start order: the recorder when recording, the links, one
#: guidance per chaser, the plant last (step 0 waits for the guidance nodes and the recorder).
DOCKING_GRAPH = (
    RECORDER,
    NodeSpec(PACKAGE, 'comm_link', (('episode_file', EPISODE_FILE),)),
    *(NodeSpec(PACKAGE, 'docking_guidance', (('episode_file', EPISODE_FILE), ('agent', i)),
               name=f'docking_guidance_{i}') for i in range(N_AGENTS)),
    NodeSpec(PACKAGE, 'docking_plant', (
        ('episode_file', EPISODE_FILE), ('result_file', RESULT_FILE),
        ('recorder', IfRecording(RECORDER.node_name, '')))),
)


@dataclass
class DockingGraph(EpisodeGraph):
    """``setup`` is a :class:`~.core.episode.DockingEpisodeFile`; ``node_params`` may hold
    extra parameters of a node (``{'docking_plant': ('name:=value',)}``)."""

    nodes: ClassVar[tuple[NodeSpec, ...]] = DOCKING_GRAPH
    #: Every node but the recorder is on a control step's critical path.
    control_loop: ClassVar[tuple[str, ...]] = (
        'docking_plant', 'comm_link', *(f'docking_guidance_{i}' for i in range(N_AGENTS)))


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
        return outcome.exit_code
    row = outcome.result
    fuel = ', '.join(f'{row[f"fuel_{i}"]:.3f}' for i in range(N_AGENTS))
    print(f'{outcome.wall:.1f} s wall; min inter-agent distance {row["min_distance"]:.3f} m; '
          f'fuel {fuel} N s; rejected {row["rejected"] or "none"}')
    if row['success']:
        print(f'verdict: SUCCESS: all docked at {row["dock_time"]:.1f} s')
    else:
        print(f'verdict: FAILURE ({row["cause"]})')
    if outcome.lost:
        print(f'lost a node: {outcome.cause}; see the node logs in {out}')
    return outcome.exit_code
