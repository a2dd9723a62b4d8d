"""The ROS graph of one episode, as separate node processes (what ``spacegnc launch`` runs).

Every node is its own process, started from the built workspace like ``ros2 run`` would, in its
own process group, on one ``ROS_DOMAIN_ID``; all read their section of one episode file. The
launcher waits for the monitor's verdict, a node dying, a timeout or Ctrl-C, then stops every
process (SIGINT, then SIGKILL after a grace period): nothing is left behind.

With ``rt_priority`` the nodes run under the real-time policy SCHED_FIFO (``chrt``), as a
flight-software or ros2_control deployment runs its control loop: the nodes on the tick's
critical path (``control_loop``) at that priority, the others ten below. A node then runs until
it blocks instead of being time-sliced against the listeners off the loop, so on two cores the
tick's chain of wake-ups no longer waits behind them (``benchmarks/graph_episode.py``). It needs
the right to (root, CAP_SYS_NICE or an rtprio limit); without it the graph refuses to start.
"""

from __future__ import annotations

import argparse
import json
import os
import random
import signal
import subprocess
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import ClassVar

import yaml
from spacegnc_util.core.dataclass_io import to_dict

from episode_loop.core.episode_setup import EpisodeSetup
from episode_loop.graph_nodes import EPISODE_GRAPH, NodeSpec, ParamValue, run_arguments

#: (package, executable) of the episode's nodes (the recorder aside), in start order.
EPISODE_NODES = tuple((node.package, node.executable) for node in EPISODE_GRAPH
                      if not node.recording)

#: What starts one node: (label, package, executable, ``--ros-args`` arguments).
Command = tuple[str, str, str, list[str]]


def executable(package: str, name: str) -> Path:
    """``<prefix>/lib/<package>/<name>`` of the sourced workspace (``ros2 run``'s lookup)."""
    for prefix in os.environ.get('AMENT_PREFIX_PATH', '').split(os.pathsep):
        path = Path(prefix) / 'lib' / package / name
        if prefix and path.is_file() and os.access(path, os.X_OK):
            return path
    raise ValueError(f'{package} {name}: no such executable in the workspace '
                     '(AMENT_PREFIX_PATH; run tools/bootstrap)')


def write_episode_file(setup: EpisodeSetup, run_dir: Path) -> Path:
    """``run_dir/episode.yaml``: every node's section of the episode."""
    run_dir.mkdir(parents=True, exist_ok=True)
    path = run_dir / 'episode.yaml'
    path.write_text(yaml.safe_dump(to_dict(setup), sort_keys=False))
    return path


def launch_options(args: argparse.Namespace) -> dict:
    """The graph's keyword arguments from ``spacegnc launch``'s ``--domain-id``, ``--record``
    and ``--rt-priority`` (a fresh domain when none is given)."""
    options = {'record': Path(args.record).resolve() if args.record else None,
               'rt_priority': args.rt_priority}
    if args.domain_id is not None:
        options['domain_id'] = args.domain_id
    return options


def check_rt_priority(priority: int) -> None:
    """ValueError naming ``rt_priority`` unless SCHED_FIFO at ``priority`` is allowed here."""
    if not 11 <= priority <= 99:
        raise ValueError(f'rt_priority: must be in 11..99 (the nodes off the control loop run '
                         f'10 below), got {priority}')
    try:
        probe = subprocess.run(['chrt', '-f', str(priority), 'true'], capture_output=True,
                               text=True, check=False)
    except FileNotFoundError:
        raise ValueError('rt_priority: chrt (util-linux) is not installed') from None
    if probe.returncode:
        raise ValueError(f'rt_priority: SCHED_FIFO is not allowed here (needs root, '
                         f'CAP_SYS_NICE or an rtprio limit): {probe.stderr.strip()}')


def fresh_domain_id() -> int:
    """A DDS domain for one episode, at random in 1..232 (0 is everyone's default; Fast DDS
    maps ids above 232 to ports past 65535). Episodes that must never meet pass their own."""
    return random.SystemRandom().randint(1, 232)


@dataclass
class GraphResult:
    """Outcome of one graph episode: the monitor's result, or why there is none."""

    result: dict | None
    cause: str = ''
    logs: dict[str, str] = field(default_factory=dict)
    wall: float = 0.0


@dataclass
class EpisodeGraph:
    """Starts, watches and stops the node processes of one episode: the nodes of
    :attr:`nodes` (:mod:`episode_loop.graph_nodes`), then ``extra_nodes``; ``node_params``
    adds ``name:=value`` parameters to the node of that name."""

    setup: EpisodeSetup
    run_dir: Path
    domain_id: int = field(default_factory=fresh_domain_id)
    mode: str = 'lockstep'
    namespace: str = ''
    record: Path | None = None
    extra_nodes: tuple[tuple[str, str, tuple[str, ...]], ...] = ()
    node_params: dict[str, tuple[str, ...]] = field(default_factory=dict)
    rt_priority: int = 0
    _processes: dict[str, subprocess.Popen] = field(default_factory=dict, init=False)

    #: The node table this graph starts from.
    nodes: ClassVar[tuple[NodeSpec, ...]] = EPISODE_GRAPH
    #: The nodes (process labels) on the tick's critical path.
    control_loop: ClassVar[tuple[str, ...]] = ('plant_sim', 'nav_noise', 'ctc_controller')

    def __post_init__(self) -> None:
        if self.rt_priority:
            check_rt_priority(self.rt_priority)

    def run(self, timeout: float) -> GraphResult:
        """Run to the verdict (or ``timeout`` wall seconds); always stops every process."""
        episode_file = write_episode_file(self.setup, self.run_dir)
        result_file = self.run_dir / 'result.json'
        result_file.unlink(missing_ok=True)
        start = time.monotonic()
        try:
            for label, package, name, args in self.commands(episode_file, result_file):
                self._start(package, name, args, label)
            cause = self._wait(result_file, start + timeout)
        finally:
            self.stop()
        result = json.loads(result_file.read_text()) if result_file.is_file() else None
        return GraphResult(result, cause, self._logs(), time.monotonic() - start)

    def arguments(self, episode_file: Path, result_file: Path) -> dict[str, ParamValue]:
        """The run's values of the table's arguments (:data:`~.graph_nodes.ARGUMENTS`)."""
        return run_arguments(str(episode_file), str(result_file), self.mode,
                             '' if self.record is None else str(self.record))

    def commands(self, episode_file: Path, result_file: Path) -> list[Command]:
        """What :meth:`run` starts, in order, for these episode and result files."""
        args = self.arguments(episode_file, result_file)
        commands = []
        for node in self.nodes:
            if node.runs(args):
                ros_args = node.ros_args(args)
                for assignment in self.node_params.get(node.node_name, ()):
                    ros_args += ['-p', assignment]
                commands.append((node.node_name, node.package, node.executable, ros_args))
        commands += [(name, package, name, list(args)) for package, name, args in self.extra_nodes]
        return commands

    def _start(self, package: str, name: str, args: list[str], label: str = '') -> None:
        """Start executable ``name`` of ``package``; ``label`` (default ``name``) names its
        process and log when one executable runs several times (one guidance per chaser)."""
        label = label or name
        env = {**os.environ, 'ROS_DOMAIN_ID': str(self.domain_id),
               'ROS_AUTOMATIC_DISCOVERY_RANGE': os.environ.get(
                   'ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST'),
               'PYTHONUNBUFFERED': '1'}
        ros_args = ['--ros-args', *args]
        if self.namespace:
            ros_args += ['-r', f'__ns:={self.namespace}']
        command = [str(executable(package, name)), *ros_args]
        if self.rt_priority:
            priority = self.rt_priority - 10 * (label not in self.control_loop)
            command = ['chrt', '-f', str(priority), *command]
        log = (self.run_dir / f'{label}.log').open('w')
        self._processes[label] = subprocess.Popen(
            command, env=env, stdout=log,
            stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL, start_new_session=True)
        log.close()

    def _wait(self, result_file: Path, deadline: float) -> str:
        while time.monotonic() < deadline:
            if result_file.is_file():
                return ''
            for name, process in self._processes.items():
                if process.poll() is not None:
                    # The monitor notices a lost node within its watch period: give its
                    # verdict (which names the node) time to reach the disk.
                    settle = time.monotonic() + 10.0
                    while time.monotonic() < settle and not result_file.is_file():
                        time.sleep(0.05)
                    if result_file.is_file():
                        return ''
                    return f'node {name} exited with code {process.returncode}'
            time.sleep(0.05)
        return 'timeout'

    def stop(self, grace: float = 5.0) -> None:
        """SIGINT every process group, SIGKILL what is left after ``grace`` seconds.

        A recorder is given time to drain what is still queued for it first: it is idle (under
        5 % of a core for 0.5 s) once it has written everything the episode published.
        """
        recorder = self._processes.get('recorder')
        if recorder is not None and recorder.poll() is None:
            _wait_idle(recorder.pid, timeout=60.0)
        for process in self._processes.values():
            if process.poll() is None:
                _signal_group(process, signal.SIGINT)
        deadline = time.monotonic() + grace
        for process in self._processes.values():
            try:
                process.wait(timeout=max(0.0, deadline - time.monotonic()))
            except subprocess.TimeoutExpired:
                _signal_group(process, signal.SIGKILL)
                process.wait()

    @property
    def pids(self) -> dict[str, int]:
        """Process ids of the running nodes, by node name."""
        return {name: process.pid for name, process in self._processes.items()}

    def _logs(self) -> dict[str, str]:
        return {name: (self.run_dir / f'{name}.log').read_text(errors='replace')
                for name in self._processes if (self.run_dir / f'{name}.log').is_file()}


def _wait_idle(pid: int, timeout: float, window: float = 0.5, share: float = 0.05) -> None:
    """Until process ``pid`` uses less than ``share`` of a core over ``window`` seconds."""
    ticks_per_second = os.sysconf('SC_CLK_TCK')

    def cpu_seconds() -> float:
        try:
            fields = Path(f'/proc/{pid}/stat').read_text().rsplit(')', 1)[1].split()
        except OSError:
            return -1.0
        return (int(fields[11]) + int(fields[12])) / ticks_per_second

    deadline = time.monotonic() + timeout
    before = cpu_seconds()
    while time.monotonic() < deadline and before >= 0:
        time.sleep(window)
        after = cpu_seconds()
        if after < 0 or after - before < share * window:
            return
        before = after


def _signal_group(process: subprocess.Popen, signum: int) -> None:
    try:
        os.killpg(process.pid, signum)
    except ProcessLookupError:
        pass
