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
the right to (root, CAP_SYS_NICE or an rtprio limit); without it the graph refuses to start. A
real-time node that stops sleeping (seen once here: plant_sim and nav_noise at 95 % of a core
each before tick 0, in a fault-matrix trial among SIGKILLed graphs; cause not found) holds the
cores and starves everything else, its launcher included; so each gets ``RLIMIT_RTTIME``: after
:data:`RT_BUDGET_S` of CPU without sleeping the kernel sends it SIGXCPU (SIGKILL a second later),
and the launcher names it. A node sleeps every tick, and its start-up (imports) passes in 0.5 s.
Seen in the fault matrix: ``target_sim`` spinning once the plant, its clock, was killed; so a
node that died of SIGXCPU is named only when no other died with it.

Nodes die with their launcher: each is started asking the kernel for SIGKILL when the process
that started it dies (``prctl(PR_SET_PDEATHSIG)``, Linux), so a launcher killed by SIGKILL (a
``spacegnc launch``, or a campaign worker) leaves no graph running on.

A node that dies ends the episode: the launcher names it (:attr:`GraphResult.lost`, and the
cause, even when the monitor's verdict, which names it too, came first) and stops the rest.
What a killed node leaves in ``/dev/shm`` goes with it: Fast DDS gives each participant a
segment (``fastrtps_<16 hex>``) and a lock file (``_el``) it holds while alive, and a process
that dies by a signal leaves both behind (nothing else removes them). The launcher reads the
lock files each node holds (``/proc/<pid>/fd``) while it runs and, once every node is stopped,
removes those that no process holds any more: the participants' segments, and the port locks
of its own domain's ports (only its graph uses them). It keeps the list in ``run_dir``
(:data:`SHM_RECORD`) while the graph runs, so that when the launcher itself is killed (a
campaign worker: its nodes die with it) whoever runs in that folder next removes what they
left (:func:`remove_recorded_shm`). Port segments and their semaphores
(``fastrtps_port<N>``, ``sem.fastrtps_port<N>_mutex``) are Fast DDS's own cache of a port: it
keeps them after a clean exit too, and the next participant on that port takes them over.

Domains. A ``ROS_DOMAIN_ID`` given is checked to be in 0..232: Fast DDS on one host maps domain
``d`` to the UDP ports ``7400 + 250 d`` (discovery multicast) up to ``7400 + 250 d + 249``
(unicast: ``7410 + 250 d + 2 p`` for participant ``p``), past 65535 above 232. With none given
the graph takes a *free* domain, in random order from 1..232 (or the ``SPACEGNC_DOMAIN_IDS``
range, e.g. ``140-150``, to keep a test suite's graphs apart): one where no socket of this host
(this network namespace) is bound to any of the domain's ports, read from ``/proc/net/udp`` and
``/proc/net/udp6`` (off Linux: the domain's participant-0 unicast port can be bound on
loopback), and that no other spacegnc graph has claimed: a graph holds an exclusive ``flock`` on
``<tmp>/spacegnc-domains/<d>.lock`` from the pick to its end, so graphs started at the same
instant (a campaign's workers) never share one before their nodes bind its ports. A ``--domain-id``
given is used as it is (e.g. to join rviz on purpose).

Transport. On this host (``ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST``, the default) the nodes
talk UDP on the loopback interface only, through a Fast DDS participant profile the launcher
writes to ``run_dir`` (:data:`LOOPBACK_PROFILE`), with the range ``SYSTEM_DEFAULT`` so that
rmw_fastrtps takes the profile's transports (for ``LOCALHOST`` it sets shared memory and UDP
on every interface itself, whatever the profile says). Fast DDS's shared-memory transport lost
graphs for good under load: in a lockstep stall of the shipped-policy test (1 run in 17 beside
a second graph test on the 2 shared cores) ``plant_sim`` was deaf to what was sent to it after
tick 0 went out: the controller had published the efforts of tick 0 and the plant never took
them, and a participant that joined later got neither its states nor its discovery info, while
the peers it had reached before still got what it sent. Nothing died, nothing was rejected, no
timeout fired. The likely mechanism, documented Fast DDS behaviour: a process opening a
shared-memory port judges it dead when the port's listeners do not answer a health check
within ``healthy_check_timeout_ms`` (1 s) and creates it anew, which leaves a live but starved
(or one SIGKILLed elsewhere: the ``fastrtps_port70xx`` ports are shared by the participants of
every domain on the host) listener on the old one. UDP keeps no such state: the kernel queues
what a starved node has not read yet, and reliable QoS resends what a full queue dropped.
Bound to 127.0.0.1 the nodes are also unreachable from the network (rmw's ``LOCALHOST`` binds
0.0.0.0). Every reliable writer sends a heartbeat every 0.1 s (Fast DDS's default: 3 s): a
datagram the kernel dropped from a starved reader's full socket is found missing by the gap the
next one leaves, but the *last* ones of an episode have no next one, only the heartbeat; with
3 s the launcher had stopped the recorder before they came again (a bag without target_sim's
last 0.6 s, under load average 11). Another range (``SUBNET``: docker compose, rviz on another
host) is left as it is.
"""

from __future__ import annotations

import argparse
import ctypes
import fcntl
import json
import os
import random
import resource
import signal
import socket
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import IO, ClassVar

import yaml
from spacegnc_util.core.dataclass_io import to_dict

from episode_loop.core.episode_setup import EpisodeSetup
from episode_loop.graph_nodes import (
    EPISODE_GRAPH,
    RESULT_FILE,
    NodeSpec,
    ParamValue,
    run_arguments,
)

#: (package, executable) of the episode's nodes (the recorder aside), in start order.
EPISODE_NODES = tuple((node.package, node.executable) for node in EPISODE_GRAPH
                      if not node.recording)

#: What starts one node: (label, package, executable, ``--ros-args`` arguments).
Command = tuple[str, str, str, list[str]]

#: The Fast DDS participant profile of a graph's nodes on one host: UDPv4 on 127.0.0.1 only
#: (no shared-memory transport), discovery by unicast to the ports of participants 0 to 31 of
#: the domain (Fast DDS's default is 4: a graph has 7 to 9; no multicast locator: the empty
#: unicast one keeps Fast DDS from adding it, as rmw does).
LOOPBACK_PROFILE = """<?xml version="1.0" encoding="UTF-8" ?>
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <transport_descriptors>
    <transport_descriptor>
      <transport_id>loopback_udp</transport_id>
      <type>UDPv4</type>
      <interfaceWhiteList><address>127.0.0.1</address></interfaceWhiteList>
      <maxInitialPeersRange>32</maxInitialPeersRange>
    </transport_descriptor>
  </transport_descriptors>
  <participant profile_name="spacegnc_graph" is_default_profile="true">
    <rtps>
      <builtin>
        <metatrafficUnicastLocatorList><locator/></metatrafficUnicastLocatorList>
        <initialPeersList>
          <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
        </initialPeersList>
      </builtin>
      <userTransports><transport_id>loopback_udp</transport_id></userTransports>
      <useBuiltinTransports>false</useBuiltinTransports>
    </rtps>
  </participant>
  <data_writer profile_name="spacegnc_writer" is_default_profile="true">
    <times>
      <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
    </times>
  </data_writer>
</profiles>
"""
#: Where a graph writes :data:`LOOPBACK_PROFILE`, in its ``run_dir``.
PROFILE_FILE = 'fastdds_loopback.xml'


def transport_environment(run_dir: Path, discovery_range: str) -> dict[str, str]:
    """The environment that puts a graph's nodes on :data:`LOOPBACK_PROFILE` when they run on
    this host only (``discovery_range`` ``LOCALHOST``; the profile is written to ``run_dir``);
    another range as it is."""
    if discovery_range != 'LOCALHOST':
        return {'ROS_AUTOMATIC_DISCOVERY_RANGE': discovery_range}
    profile = Path(run_dir) / PROFILE_FILE
    profile.write_text(LOOPBACK_PROFILE)
    return {'ROS_AUTOMATIC_DISCOVERY_RANGE': 'SYSTEM_DEFAULT',
            'FASTRTPS_DEFAULT_PROFILES_FILE': str(profile)}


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
    """The graph's keyword arguments from ``spacegnc launch``'s ``--domain-id``, ``--record``,
    ``--rt-priority`` (a free domain when none is given) and ``--foxglove`` (the live bridge,
    episode_bags' ``foxglove_bridge``, as one more node); a bad one is a ValueError."""
    options = {'record': Path(args.record).resolve() if args.record else None,
               'rt_priority': args.rt_priority}
    port = getattr(args, 'foxglove', None)
    if port is not None:
        if not 0 < port < 65536:
            raise ValueError(f'foxglove: a TCP port is 1..65535, got {port}')
        options['extra_nodes'] = (('episode_bags', 'foxglove_bridge', (
            '-p', f'port:={port}', '-p', 'use_sim_time:=true')),)
    if args.domain_id is not None:
        options['domain_id'] = check_domain_id(args.domain_id)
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


#: The largest ROS_DOMAIN_ID Fast DDS can use on one host (its ports stay below 65536).
MAX_DOMAIN_ID = 232
#: The RTPS port mapping Fast DDS uses: domain ``d`` owns ports ``PORT_BASE + DOMAIN_GAIN d``
#: up to ``+ DOMAIN_GAIN - 1``; participant ``p``'s metatraffic unicast is ``+ 10 + 2 p``.
PORT_BASE, DOMAIN_GAIN = 7400, 250
#: Environment variable restricting the domains a graph picks from (``LOW-HIGH``).
DOMAIN_RANGE_VARIABLE = 'SPACEGNC_DOMAIN_IDS'


def check_domain_id(domain_id: object) -> int:
    """``domain_id`` if it is an integer in 0..232; else a ValueError naming ``domain_id``."""
    if isinstance(domain_id, bool) or not isinstance(domain_id, int) or not (
            0 <= domain_id <= MAX_DOMAIN_ID):
        raise ValueError(f'domain_id: must be an integer in 0..{MAX_DOMAIN_ID} (Fast DDS on '
                         f'one host uses UDP ports {PORT_BASE} + {DOMAIN_GAIN} * id), got '
                         f'{domain_id!r}')
    return domain_id


def domain_ports(domain_id: int) -> range:
    """The UDP ports Fast DDS participants of ``domain_id`` bind on this host."""
    first = PORT_BASE + DOMAIN_GAIN * domain_id
    return range(first, first + DOMAIN_GAIN)


def bound_udp_ports() -> set[int] | None:
    """Local ports of every UDP socket of this network namespace (``/proc/net/udp``, ``udp6``);
    ``None`` where those tables cannot be read."""
    ports: set[int] = set()
    read = False
    for table in ('/proc/net/udp', '/proc/net/udp6'):
        try:
            lines = Path(table).read_text().splitlines()[1:]
        except OSError:
            continue
        read = True
        for line in lines:
            fields = line.split()
            if len(fields) > 1 and ':' in fields[1]:
                ports.add(int(fields[1].rsplit(':', 1)[1], 16))
    return ports if read else None


def domain_in_use(domain_id: int, bound: set[int] | None = None) -> bool:
    """Whether a live participant (any socket) holds one of the domain's ports on this host."""
    bound = bound_udp_ports() if bound is None else bound
    if bound is not None:
        return any(port in bound for port in domain_ports(domain_id))
    probe = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    try:        # no tables: participant 0's metatraffic unicast port, as Fast DDS binds it
        probe.bind(('127.0.0.1', PORT_BASE + DOMAIN_GAIN * domain_id + 10))
    except OSError:
        return True
    finally:
        probe.close()
    return False


def domain_candidates() -> list[int]:
    """The domains a graph may pick, in random order: 1..232, or ``SPACEGNC_DOMAIN_IDS``."""
    text = os.environ.get(DOMAIN_RANGE_VARIABLE, '').strip()
    low, high = 1, MAX_DOMAIN_ID
    if text:
        first, _, last = text.partition('-')
        try:
            low, high = int(first), int(last or first)
        except ValueError:
            raise ValueError(f'{DOMAIN_RANGE_VARIABLE}: expected LOW-HIGH (e.g. 140-150), got '
                             f'{text!r}') from None
        for value in (low, high):
            check_domain_id(value)
        if low > high:
            raise ValueError(f'{DOMAIN_RANGE_VARIABLE}: {low} > {high}')
    candidates = list(range(low, high + 1))
    random.SystemRandom().shuffle(candidates)
    return candidates


def _claim_file(domain_id: int) -> IO[str] | None:
    """An exclusive lock on ``<tmp>/spacegnc-domains/<d>.lock`` (held until closed), or None if
    another process holds it. Where no lock can be made the ports check alone decides."""
    folder = Path(tempfile.gettempdir()) / 'spacegnc-domains'
    try:
        if not folder.is_dir():
            folder.mkdir(exist_ok=True)
            folder.chmod(0o1777)        # every user's graphs claim here (sticky, like /tmp)
        stream = (folder / f'{domain_id}.lock').open('a')
    except OSError:
        return _NO_LOCK
    try:
        fcntl.flock(stream, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        stream.close()
        return None
    return stream


class _NoLock:
    """Stands for a claim where no lock file can be made (nothing to release)."""

    def close(self) -> None:
        pass


_NO_LOCK = _NoLock()


def claim_free_domain() -> tuple[int, IO[str]]:
    """A free domain (see the module docstring) and the claim to close when its graph ends.

    :raises ValueError: naming ``domain_id`` when every candidate is in use.
    """
    bound = bound_udp_ports()
    candidates = domain_candidates()
    for domain_id in candidates:
        if domain_in_use(domain_id, bound):
            continue
        claim = _claim_file(domain_id)
        if claim is None:
            continue
        if domain_in_use(domain_id):      # bound since the first look: leave it
            claim.close()
            continue
        return domain_id, claim
    raise ValueError(f'domain_id: no free ROS domain among {min(candidates)}..'
                     f'{max(candidates)} (every one has a participant or a spacegnc graph)')


def fresh_domain_id() -> int:
    """A domain no live participant uses and no spacegnc graph has claimed, now (not claimed
    by this call: a graph given it explicitly shares it with whoever picks it next)."""
    domain_id, claim = claim_free_domain()
    claim.close()
    return domain_id


PR_SET_PDEATHSIG = 1
#: CPU seconds a real-time node may run without sleeping before SIGXCPU (module docstring).
RT_BUDGET_S = 1.0


def _die_with_launcher(launcher: int, realtime: bool = False) -> None:
    """In a node process before it runs (``preexec_fn``): SIGKILL when the launcher dies; a
    real-time node also gets its budget of CPU without sleeping (``RLIMIT_RTTIME``)."""
    if sys.platform.startswith('linux'):
        _LIBC.prctl(PR_SET_PDEATHSIG, int(signal.SIGKILL), 0, 0, 0)
        if os.getppid() != launcher:      # the launcher died before the prctl
            os._exit(1)
        if realtime:
            budget = int(RT_BUDGET_S * 1e6)
            resource.setrlimit(resource.RLIMIT_RTTIME, (budget, 2 * budget))


_LIBC = ctypes.CDLL(None, use_errno=True) if sys.platform.startswith('linux') else None

#: Where Fast DDS keeps its shared-memory segments and their lock files (Linux).
SHM_DIR = Path('/dev/shm')


def shm_locks(pid: int) -> set[str]:
    """The Fast DDS lock files in :data:`SHM_DIR` that process ``pid`` holds open: its
    participant segment's (``fastrtps_<16 hex>_el``) and its ports' (``fastrtps_port<N>_el``)."""
    names = set()
    try:
        fds = os.listdir(f'/proc/{pid}/fd')
    except OSError:
        return names
    for fd in fds:
        try:
            target = os.readlink(f'/proc/{pid}/fd/{fd}')
        except OSError:
            continue
        folder, _, name = target.rpartition('/')
        if folder == str(SHM_DIR) and name.startswith('fastrtps_') and name.endswith(
                ('_el', '_sl')):
            names.add(name)
    return names


def shm_lock_held(name: str) -> bool | None:
    """Whether some live process holds the lock file ``name`` (None: there is no such file)."""
    try:
        fd = os.open(SHM_DIR / name, os.O_RDWR)
    except FileNotFoundError:
        return None
    except OSError:
        return True                     # not ours to judge (another user's)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        return True
    finally:
        os.close(fd)
    return False


def shm_port(name: str) -> int | None:
    """The port of a Fast DDS port file's name (``fastrtps_port7413_el``: 7413); None for a
    participant segment's (``fastrtps_<16 hex>``)."""
    port = name.removeprefix('fastrtps_port').removesuffix('_el').removesuffix('_sl')
    return int(port) if port != name and port.isdigit() else None


def remove_dead_shm(locks: set[str], ports: range | None) -> list[str]:
    """Remove what the dead holders of ``locks`` left in :data:`SHM_DIR` (see the module
    docstring): a participant segment and its lock; a port lock of ``ports`` (None: none).
    Returns the names removed."""
    removed = []
    for name in sorted(locks):
        port = shm_port(name)
        if port is not None and (ports is None or port not in ports):
            continue
        if shm_lock_held(name) is not False:
            continue
        for victim in (name,) if port is not None else (name, name[:-3]):
            try:
                (SHM_DIR / victim).unlink()
                removed.append(victim)
            except FileNotFoundError:
                pass
    return removed


#: The running graph's record of its nodes' shared-memory locks, in its ``run_dir``.
SHM_RECORD = '.shm_locks'


def remove_recorded_shm(run_dir: Path) -> list[str]:
    """Remove what the nodes of a graph that ran in ``run_dir`` and was killed with its launcher
    left in /dev/shm (their participant segments: :data:`SHM_RECORD`); the names removed."""
    record = Path(run_dir) / SHM_RECORD
    try:
        locks = set(record.read_text().split())
    except OSError:
        return []
    removed = remove_dead_shm(locks, None)
    record.unlink(missing_ok=True)
    return removed


#: ``spacegnc launch``'s exit code when a node of the graph died (:attr:`GraphResult.lost`).
LOST_NODE_EXIT = 3


@dataclass
class GraphResult:
    """Outcome of one graph episode: the monitor's result, or why there is none.

    :param lost: the node whose process ended before the verdict ('' when none did); ``cause``
        then names it, even when the monitor's verdict (``lost_node:<name>``) came as well.
    :param shm_removed: what the killed nodes left in ``/dev/shm`` and the launcher removed.
    """

    result: dict | None
    cause: str = ''
    logs: dict[str, str] = field(default_factory=dict)
    wall: float = 0.0
    lost: str = ''
    shm_removed: tuple[str, ...] = ()

    @property
    def exit_code(self) -> int:
        """``spacegnc launch``'s: 0 success, 1 a failed verdict or no verdict, 3 a node lost."""
        if self.lost:
            return LOST_NODE_EXIT
        return 0 if self.result is not None and self.result.get('success') else 1


@dataclass
class EpisodeGraph:
    """Starts, watches and stops the node processes of one episode: the nodes of
    :attr:`nodes` (:mod:`episode_loop.graph_nodes`), then ``extra_nodes``; ``node_params``
    adds ``name:=value`` parameters to the node of that name."""

    setup: EpisodeSetup
    run_dir: Path
    domain_id: int | None = None       # None: a free one, claimed until the run ends
    mode: str = 'lockstep'
    namespace: str = ''
    record: Path | None = None
    extra_nodes: tuple[tuple[str, str, tuple[str, ...]], ...] = ()
    node_params: dict[str, tuple[str, ...]] = field(default_factory=dict)
    rt_priority: int = 0
    _processes: dict[str, subprocess.Popen] = field(default_factory=dict, init=False)
    _claim: IO[str] | None = field(default=None, init=False, repr=False)
    _shm: dict[str, set[str]] = field(default_factory=dict, init=False, repr=False)
    _lost: str = field(default='', init=False, repr=False)
    _transport: dict[str, str] = field(default_factory=dict, init=False, repr=False)

    #: The node table this graph starts from.
    nodes: ClassVar[tuple[NodeSpec, ...]] = EPISODE_GRAPH
    #: The nodes (process labels) on the tick's critical path.
    control_loop: ClassVar[tuple[str, ...]] = ('plant_sim', 'nav_noise', 'ctc_controller')

    def __post_init__(self) -> None:
        if self.rt_priority:
            check_rt_priority(self.rt_priority)
        if self.domain_id is None:
            self.domain_id, self._claim = claim_free_domain()
        else:
            check_domain_id(self.domain_id)

    def run(self, timeout: float) -> GraphResult:
        """Run to the verdict (or ``timeout`` wall seconds); always stops every process."""
        remove_recorded_shm(self.run_dir)       # a graph killed here with its launcher
        episode_file = write_episode_file(self.setup, self.run_dir)
        self._transport = transport_environment(
            self.run_dir, os.environ.get('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST'))
        result_file = self.run_dir / 'result.json'
        result_file.unlink(missing_ok=True)
        start = time.monotonic()
        picked = self._claim is not None
        self._lost = ''
        self._shm.clear()
        cause = None
        try:
            for label, package, name, args in self.commands(episode_file, result_file):
                self._start(package, name, args, label)
            cause = self._wait(result_file, start + timeout)
        finally:
            self.stop(drain_first=cause == '')
            locks = set().union(*self._shm.values())
            removed = remove_dead_shm(locks, domain_ports(self.domain_id) if picked else None)
            (self.run_dir / SHM_RECORD).unlink(missing_ok=True)
            self.release_domain()
        result = json.loads(result_file.read_text()) if result_file.is_file() else None
        return GraphResult(result, cause, self._logs(), time.monotonic() - start, self._lost,
                           tuple(removed))

    @property
    def judges(self) -> set[str]:
        """The nodes that write the result file (the monitor): none is left to name another."""
        return {node.node_name for node in self.nodes
                if any(value == RESULT_FILE for _, value in node.parameters)}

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
        env = {**os.environ, 'ROS_DOMAIN_ID': str(self.domain_id), **self._transport,
               'PYTHONUNBUFFERED': '1'}
        ros_args = ['--ros-args', *args]
        if self.namespace:
            ros_args += ['-r', f'__ns:={self.namespace}']
        command = [str(executable(package, name)), *ros_args]
        if self.rt_priority:
            priority = self.rt_priority - 10 * (label not in self.control_loop)
            command = ['chrt', '-f', str(priority), *command]
        log = (self.run_dir / f'{label}.log').open('w')
        launcher = os.getpid()
        self._processes[label] = subprocess.Popen(
            command, env=env, stdout=log, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
            start_new_session=True,
            preexec_fn=lambda: _die_with_launcher(launcher, bool(self.rt_priority)))
        log.close()

    def release_domain(self) -> None:
        """Let other graphs pick this graph's domain again (a picked one; the end of the
        process does it too)."""
        if self._claim is not None:
            self._claim.close()
            self._claim = None

    def _wait(self, result_file: Path, deadline: float) -> str:
        scan = 0.0
        while time.monotonic() < deadline:
            if result_file.is_file():
                return ''
            if time.monotonic() >= scan:          # who holds which shared memory, each second
                self._scan_shm()
                scan = time.monotonic() + 1.0
            dead = [(name, p) for name, p in self._processes.items() if p.poll() is not None]
            if dead:
                # Several at once: a real-time node that spun after another died (its clock)
                # was starving this process, and its SIGXCPU (the budget) is the consequence.
                name, process = min(dead, key=lambda d: d[1].returncode == -signal.SIGXCPU)
                self._lost = name
                # The monitor notices a lost node 5 s after its last alive message, or, one
                # killed before its first came, after 7.5 s of a lockstep graph's silence (1.5×
                # its silence_timeout): give its verdict, which names the node, time to reach
                # the disk (20 s: at load average 11 one verdict took over 12 s).
                settle = time.monotonic() + (0.0 if name in self.judges else 20.0)
                while time.monotonic() < settle and not result_file.is_file():
                    time.sleep(0.05)
                return f'node {name} exited with code {process.returncode}'
            time.sleep(0.05)
        return 'timeout'

    def _scan_shm(self) -> None:
        """Add the locks each node holds now; keep the list on disk when it grew."""
        known = sum(map(len, self._shm.values()))
        for name, process in self._processes.items():
            self._shm.setdefault(name, set()).update(shm_locks(process.pid))
        if sum(map(len, self._shm.values())) != known:
            (self.run_dir / SHM_RECORD).write_text('\n'.join(sorted(
                set().union(*self._shm.values()))) + '\n')

    def stop(self, grace: float = 5.0, drain_first: bool = True) -> None:
        """SIGINT every process group, SIGKILL what is left after ``grace`` seconds.

        A recorder is given time to drain what is still queued for it: it is idle (under 5 % of
        a core for 1 s, ten writers' heartbeats: what a full socket dropped comes again within
        that) once it has written everything the episode published. After the
        verdict (``drain_first``) the graph is quiet and the recorder drains before the rest
        stop; after a lost node or a timeout the rest may go on publishing (a plant in its safe
        hold steps on), so they are stopped first, and the recorder drains what they sent.
        """
        recorder = self._processes.get('recorder')
        if recorder is not None and recorder.poll() is None:
            if not drain_first:
                _stop([p for name, p in self._processes.items() if name != 'recorder'], grace)
            wait_idle(recorder.pid, timeout=60.0)
        _stop(list(self._processes.values()), grace)

    @property
    def pids(self) -> dict[str, int]:
        """Process ids of the running nodes, by node name."""
        return {name: process.pid for name, process in self._processes.items()}

    def _logs(self) -> dict[str, str]:
        return {name: (self.run_dir / f'{name}.log').read_text(errors='replace')
                for name in self._processes if (self.run_dir / f'{name}.log').is_file()}


def wait_idle(pid: int, timeout: float, window: float = 1.0, share: float = 0.05) -> None:
    """Until process ``pid`` is busy less than ``share`` of ``window`` seconds.

    Busy is running *or waiting for a core*: on a loaded machine a recorder with messages still
    queued may get no CPU for a while, and counting only its CPU time mistook that for idle (a
    bag lost target_sim's last 0.4 s that way). The kernel's ``schedstat`` of every thread gives
    both, ns on a core and ns runnable on a run queue.
    """

    def busy_seconds() -> float:
        try:
            tasks = list(Path(f'/proc/{pid}/task').iterdir())
        except OSError:               # the process is gone
            return -1.0
        total = 0
        for task in tasks:
            try:
                on_cpu, waiting = (task / 'schedstat').read_text().split()[:2]
            except OSError:           # a thread that ended since
                continue
            total += int(on_cpu) + int(waiting)
        return total / 1e9

    deadline = time.monotonic() + timeout
    before = busy_seconds()
    while time.monotonic() < deadline and before >= 0:
        time.sleep(window)
        after = busy_seconds()
        if after < 0 or after - before < share * window:
            return
        before = after


def _stop(processes: list[subprocess.Popen], grace: float) -> None:
    """SIGINT the groups of ``processes``, SIGKILL those left after ``grace`` seconds."""
    for process in processes:
        if process.poll() is None:
            _signal_group(process, signal.SIGINT)
    deadline = time.monotonic() + grace
    for process in processes:
        try:
            process.wait(timeout=max(0.0, deadline - time.monotonic()))
        except subprocess.TimeoutExpired:
            _signal_group(process, signal.SIGKILL)
            process.wait()


def _signal_group(process: subprocess.Popen, signum: int) -> None:
    try:
        os.killpg(process.pid, signum)
    except ProcessLookupError:
        pass
