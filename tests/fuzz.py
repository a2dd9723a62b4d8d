"""Message fuzzing of the episode graphs (``RELIABILITY.md``), seeded, bounded in count and time.

Two layers, because a trust gate stands in front of some parsers:

1. **Through the graph** (:class:`GraphFuzzer`). A client on the domain of a running lockstep
   episode (motion synchronisation or docking) sends to every topic a node of it subscribes to
   (:func:`motion_plan`, :func:`docking_plan`: the topic contracts' topics, each with the nodes
   that read it). The state topics go straight to their parsers; on the gated ones (commands,
   the plant's ``episode/status``, target_sim's ``/clock``) every message is refused before
   it is parsed, as ``untrusted``.
2. **Behind the gates** (:func:`fuzz_gates`). Each gated node is built in this process and the
   same generators' messages are handed to the callback its trusted subscription calls (after a
   serialisation round trip, as a subscription hands them over): its parser and handler, message
   by message, with the node's state known, so each outcome is checked exactly.

Every message carries at most one defect a parser looks for (its ``kind``: ``nan`` for
NaN/+-Inf anywhere or a quaternion far from unit, ``size``, ``names``) on top of values any
parser must take (+-1e300, subnormals, negative zero, empty and 10 000-character frame ids,
joints in another order, a quaternion within the parser's tolerance). Its stamp is drawn from the
past, the future, past the episode's end, the far future, the largest a ``Time`` holds, off the
nodes' grids, negative, with ``nanosec`` past 1e9; a well-formed message never gets one a node
may serve (that is a hostile state racing the real one: out of scope, ``RELIABILITY.md``).
So what each node counts is known in advance (:meth:`Subscriber.expect`), message by message,
and the graph's counts on ``episode/status`` must equal it, by topic and kind.
"""

from __future__ import annotations

import math
import os
import re
import signal
import time
from collections import Counter, defaultdict
from collections.abc import Callable, Iterable, Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np
import rclpy
from builtin_interfaces.msg import Duration as DurationMsg
from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from episode_loop.core.episode_setup import EpisodeSetup
from episode_loop.graph import EpisodeGraph, GraphResult, fresh_domain_id, write_episode_file
from episode_loop.graph_nodes import EPISODE_GRAPH
from geometry_msgs.msg import PoseStamped, WrenchStamped
from hostile import GraphClient
from nav_msgs.msg import Odometry
from rclpy.duration import Duration
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter
from rclpy.serialization import deserialize_message, serialize_message
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState
from spacegnc_util.ros import topics as T
from spacegnc_util.ros.conversions import EPOCH_NS, NS, ns_from_stamp, stamp_from_ns
from spacegnc_util.ros.topics import Topic
from std_msgs.msg import Empty
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

#: Values no parser may take, and values every parser must.
BAD = (math.nan, math.inf, -math.inf)
EXTREMES = (1e300, -1e300, 5e-324, -5e-324, 2.2250738585072014e-308, -0.0, 0.0)
_EXTREMES = np.array(EXTREMES)
FRAMES = ('world', 'base', '', 'x' * 10_000, 'w\u00f6rld/\u2603')
MANY_NAMES = tuple(f'joint{k}' for k in range(10_000))
INT32_MIN, INT32_MAX, UINT32_MAX = -2 ** 31, 2 ** 31 - 1, 2 ** 32 - 1
#: The first instant rclpy's ``Time.to_msg`` cannot write (``sec`` is an int32).
TIME_LIMIT_NS = 2 ** 31 * NS
#: Stamp classes; a well-formed message gets only those no node may serve.
WELL_FORMED_STAMPS = ('past', 'negative', 'beyond_end', 'far', 'max')
STAMPS = (*WELL_FORMED_STAMPS, 'future')
PAST = ('past', 'negative')
#: Sim seconds a stamp of the past is behind the newest /clock (the monitor lags the plant by
#: 0.5 s at most), and the future ahead of it (further than any node gets ahead in a round).
PAST_S, FUTURE_S = 2.0, 5.0
FLOOD, FLOOD_BURST = 1000, 100
#: A node's log may grow by this many lines per kind it rejects, plus this many (its untrusted
#: publishers, one line each, and the episode's own lines).
LOG_LINES_PER_KIND, LOG_LINES_EXTRA = 2, 30
#: Growth of a node's resident memory (MiB) a fuzz may cause: the topics' histories (1000
#: messages, some of 80 kB) are bounded, nothing else may grow.
MEMORY_GROWTH_MIB = 128
#: What it may still grow by over the second half of the messages: memory that grows with their
#: number is a leak (what the first half reached, the histories' high-water mark, stays).
MEMORY_LATE_GROWTH_MIB = 32


# --- drawing values -------------------------------------------------------------------------
class Draw:
    """The fuzzer's one random stream (``numpy`` generator of the seed)."""

    def __init__(self, seed: int) -> None:
        self.rng = np.random.default_rng(seed)

    def pick(self, options: Sequence[Any]) -> Any:
        return options[int(self.rng.integers(len(options)))]

    def chance(self, p: float) -> bool:
        return bool(self.rng.random() < p)

    def int(self, low: int, high: int) -> int:
        """In ``[low, high]``."""
        return int(self.rng.integers(low, high, endpoint=True))

    def values(self, n: int) -> list[float]:
        """``n`` finite values, each an extreme one or a plain one."""
        extreme = _EXTREMES[self.rng.integers(len(EXTREMES), size=n)]
        return np.where(self.rng.random(n) < 0.5, extreme, self.rng.normal(size=n)).tolist()

    def frame(self) -> str:
        return self.pick(FRAMES)

    def quaternion(self) -> list[float]:
        """A unit quaternion ``[x, y, z, w]``, drawn uniformly."""
        q = self.rng.normal(size=4)
        return (q / np.linalg.norm(q)).tolist()

    def yaw(self) -> list[float]:
        half = float(self.rng.uniform(-math.pi, math.pi))
        return [0.0, 0.0, math.sin(half), math.cos(half)]


@dataclass(frozen=True)
class Fuzzed:
    """A message, the kind its parser rejects it as (None: well-formed) and what was done."""

    msg: Any
    kind: str | None
    label: str


def _nan_into(draw: Draw, arrays: dict[str, list[float]]) -> str:
    """One value of one non-empty array becomes NaN or +-Inf; the array's name."""
    name = draw.pick([key for key, values in arrays.items() if values])
    values = arrays[name]
    values[draw.int(0, len(values) - 1)] = draw.pick(BAD)
    return name


def _bad_names(draw: Draw, names: list[str]) -> tuple[list[str], str]:
    n, i = len(names), draw.int(0, len(names) - 1)
    how = draw.pick(('unknown', 'duplicate', 'empty', 'short', 'long', 'none', 'many'))
    out = list(names)
    if how == 'unknown':
        out[i] = 'no_such_joint'
    elif how == 'duplicate':
        out[i] = out[(i + 1) % n]
    elif how == 'empty':
        out[i] = ''
    elif how == 'short':
        out = out[:-1]
    elif how == 'long':
        out = [*out, out[i]]
    elif how == 'none':
        out = []
    else:
        out = list(MANY_NAMES)
    return out, how


def _bad_length(draw: Draw, n: int, used: bool) -> int:
    """A wrong length of an array of ``n`` (one a message leaves out may be empty, not wrong)."""
    return draw.pick((0, n - 1, n + 1, 10_000) if used else (n - 1, n + 1, 10_000))


def _arrays(draw: Draw, n: int, used: Sequence[str], optional: Sequence[str],
            invalid: bool) -> tuple[dict[str, list[float]], str | None, str]:
    """The float arrays of a joint message (``used`` always n long, ``optional`` empty or n),
    with one defect (``nan`` or ``size``) when ``invalid``."""
    arrays = {key: draw.values(n) for key in used}
    arrays.update({key: draw.values(n) if draw.chance(0.3) else [] for key in optional})
    if not invalid:
        return arrays, None, 'well-formed'
    if draw.chance(0.5):
        return arrays, 'nan', f'nan in {_nan_into(draw, arrays)}'
    key = draw.pick([*used, *optional])
    length = _bad_length(draw, n, key in used)
    arrays[key] = draw.values(length)
    return arrays, 'size', f'{key} of {length}'


def _ordered(draw: Draw, names: Sequence[str]) -> tuple[list[str], list[int]]:
    """The joint names, in another order one time in five (with the order to put values in)."""
    order = draw.rng.permutation(len(names)).tolist() if draw.chance(0.2) \
        else list(range(len(names)))
    return [names[i] for i in order], order


# --- one generator per message type ---------------------------------------------------------
def joint_state(draw: Draw, names: Sequence[str], invalid: bool,
                role: str = 'state') -> Fuzzed:
    """A servicer state (``role='state'``: position, velocity; effort optional) or the efforts
    (``role='effort'``: effort; position and velocity optional)."""
    used, optional = ((('position', 'velocity'), ('effort',)) if role == 'state'
                      else (('effort',), ('position', 'velocity')))
    names_in_order, _ = _ordered(draw, names)
    content = draw.pick(('arrays', 'names')) if invalid else 'arrays'
    arrays, kind, label = _arrays(draw, len(names), used, optional, invalid and content != 'names')
    if content == 'names':
        names_in_order, how = _bad_names(draw, names_in_order)
        kind, label = 'names', f'names {how}'
    msg = JointState(name=names_in_order, **arrays)
    msg.header.frame_id = draw.frame()
    return Fuzzed(msg, kind, label)


def _orientation(draw: Draw, planar: bool, invalid: bool) -> tuple[list[float], str | None, str]:
    """A quaternion ``[x, y, z, w]``: unit (a yaw one for a planar state), one a parser takes
    (within its tolerance), or (``invalid``) one it refuses."""
    if not invalid:
        if planar:
            return draw.yaw(), None, 'well-formed'
        q = draw.quaternion()
        if draw.chance(0.3):       # not normalised, within the 0.5..1.5 a parser renormalises
            scale = float(draw.rng.uniform(0.8, 1.2))
            return [c * scale for c in q], None, 'quaternion near unit'
        return q, None, 'well-formed'
    kind = 'size' if planar else 'nan'          # the kind each parser gives a bad quaternion
    how = draw.pick(('zero', 'scaled', 'tilted') if planar else ('zero', 'scaled'))
    if how == 'zero':
        return [0.0] * 4, kind, 'quaternion zero'
    if how == 'tilted':                         # unit, but not about z
        return draw.quaternion(), kind, 'quaternion not yaw'
    scale = draw.pick((5e-324, 1e-3, 0.3, 2.0, 1e3, 1e300) if not planar
                      else (5e-324, 0.3, 0.999, 1.001, 1.2, 1e300))
    base = draw.yaw() if planar else draw.quaternion()
    return [c * scale for c in base], kind, f'quaternion x {scale:g}'


def _pose_fields(draw: Draw, planar: bool, invalid: bool
                 ) -> tuple[dict[str, list[float]], str | None, str]:
    """``position`` (3) and ``orientation`` (4), with at most one defect."""
    nan = invalid and draw.chance(0.5)
    orientation, kind, label = _orientation(draw, planar, invalid and not nan)
    fields = {'position': draw.values(3), 'orientation': orientation}
    return fields, kind, label


def _fill_pose(pose: Any, fields: dict[str, list[float]]) -> None:
    p, o = pose.position, pose.orientation
    p.x, p.y, p.z = fields['position']
    o.x, o.y, o.z, o.w = fields['orientation']


def odometry(draw: Draw, invalid: bool, planar: bool = False) -> Fuzzed:
    """A state in Odometry: pose, twist and both covariances (a planar one for docking)."""
    fields, kind, label = _pose_fields(draw, planar, invalid)
    fields['twist'] = draw.values(6)
    for key in ('pose_covariance', 'twist_covariance'):
        fields[key] = draw.values(36) if draw.chance(0.5) else [0.0] * 36
    if invalid and kind is None:
        kind, label = 'nan', f'nan in {_nan_into(draw, fields)}'
    msg = Odometry()
    msg.header.frame_id, msg.child_frame_id = draw.frame(), draw.frame()
    _fill_pose(msg.pose.pose, fields)
    lin, ang = msg.twist.twist.linear, msg.twist.twist.angular
    lin.x, lin.y, lin.z, ang.x, ang.y, ang.z = fields['twist']
    msg.pose.covariance = fields['pose_covariance']
    msg.twist.covariance = fields['twist_covariance']
    return Fuzzed(msg, kind, label)


def planar_odometry(draw: Draw, invalid: bool) -> Fuzzed:
    return odometry(draw, invalid, planar=True)


def pose(draw: Draw, invalid: bool) -> Fuzzed:
    fields, kind, label = _pose_fields(draw, False, invalid)
    if invalid and kind is None:
        kind, label = 'nan', f'nan in {_nan_into(draw, fields)}'
    msg = PoseStamped()
    msg.header.frame_id = draw.frame()
    _fill_pose(msg.pose, fields)
    return Fuzzed(msg, kind, label)


def wrench(draw: Draw, invalid: bool) -> Fuzzed:
    fields = {'wrench': draw.values(6)}
    kind, label = None, 'well-formed'
    if invalid:
        kind, label = 'nan', f'nan in {_nan_into(draw, fields)}'
    msg = WrenchStamped()
    msg.header.frame_id = draw.frame()
    f, t = msg.wrench.force, msg.wrench.torque
    f.x, f.y, f.z, t.x, t.y, t.z = fields['wrench']
    return Fuzzed(msg, kind, label)


def segment(draw: Draw, names: Sequence[str], invalid: bool) -> Fuzzed:
    """A set-point: a one-point JointTrajectory (positions, velocities, accelerations; effort
    optional)."""
    names_in_order, _ = _ordered(draw, names)
    content = draw.pick(('arrays', 'names', 'points')) if invalid else 'arrays'
    arrays, kind, label = _arrays(draw, len(names), ('positions', 'velocities', 'accelerations'),
                                  ('effort',), invalid and content == 'arrays')
    points = 1
    if content == 'names':
        names_in_order, how = _bad_names(draw, names_in_order)
        kind, label = 'names', f'names {how}'
    elif content == 'points':
        points = draw.pick((0, 2, 100))
        kind, label = 'size', f'{points} points'
    msg = JointTrajectory(joint_names=names_in_order)
    msg.header.frame_id = draw.frame()
    duration = DurationMsg(sec=draw.int(INT32_MIN, INT32_MAX), nanosec=draw.int(0, UINT32_MAX))
    msg.points = [JointTrajectoryPoint(time_from_start=duration, **arrays)
                  for _ in range(points)]
    return Fuzzed(msg, kind, label)


def clock(draw: Draw, invalid: bool) -> Fuzzed:
    """A /clock of any int32 ``sec`` and uint32 ``nanosec``: ``stamp`` when rclpy cannot hold
    it (a negative ``sec``, or past an int32 of seconds)."""
    sec = draw.pick((INT32_MIN, -1, 0, 1, 3000, INT32_MAX, draw.int(INT32_MIN, INT32_MAX)))
    nanosec = draw.pick((0, NS - 1, NS, UINT32_MAX, draw.int(0, UINT32_MAX)))
    msg = Clock(clock=Time(sec=sec, nanosec=nanosec))
    if sec >= 0 and sec * NS + nanosec < TIME_LIMIT_NS:
        return Fuzzed(msg, None, 'a time rclpy holds')
    return Fuzzed(msg, 'stamp', 'negative' if sec < 0 else 'past an int32 of seconds')


STATUS_NAMES = ('episode_monitor', 'plant_sim', 'nav_noise', '', 'x' * 1000, 'm\u00f6nitor')
STATUS_MESSAGES = ('running', 'verdict: success', 'verdict: failure (lost_node:plant_sim)',
                   '', 'x' * 2000)
STATUS_VALUES = ('nan', 'inf', '-inf', '1e300', '-1e300', '1e309', '5e-324', '-0.0', '',
                 'abc', '3.0', ' 7 ', '0x10', 'x' * 1000)


def status(draw: Draw, invalid: bool) -> Fuzzed:
    """An ``episode/status`` of a few statuses of any name, level, message and values."""
    statuses = []
    for _ in range(draw.pick((0, 1, 1, 2, 5, 10))):
        values = [KeyValue(key=draw.pick(('t', 't', 'rejected.nan', 'along', '', 'x' * 100)),
                           value=draw.pick(STATUS_VALUES))
                  for _ in range(draw.pick((0, 1, 1, 3, 10)))]
        statuses.append(DiagnosticStatus(
            level=bytes([draw.int(0, 255)]), name=draw.pick(STATUS_NAMES),
            message=draw.pick(STATUS_MESSAGES), hardware_id=draw.pick(('spacegnc', '', 'x')),
            values=values))
    return Fuzzed(DiagnosticArray(status=statuses), None, f'{len(statuses)} statuses')


def empty(draw: Draw, invalid: bool) -> Fuzzed:
    return Fuzzed(Empty(), None, 'empty')


def claims_monitor(msg: DiagnosticArray) -> bool:
    """What the plant asks of a refused status before it counts it: says it is the monitor's."""
    return any(s.name == 'episode_monitor' for s in msg.status)


# --- stamps ---------------------------------------------------------------------------------
@dataclass(frozen=True)
class Stamps:
    """Where a stamp may fall: ``clock_ns`` the newest /clock, ``grid_ns`` the coarsest grid
    of the graph's nodes (guidance's period, docking's control period), ``end_ns`` the
    episode's end."""

    clock_ns: int
    grid_ns: int
    end_ns: int

    def on_grid(self, draw: Draw, low_ns: int, high_ns: int) -> int:
        return self.grid_ns * draw.int(-(-low_ns // self.grid_ns), max(0, high_ns) //
                                       self.grid_ns)

    def draw(self, draw: Draw, well_formed: bool) -> tuple[Time, str]:
        """A stamp and its class; off the grid one time in five, ``nanosec`` past 1e9 one time
        in five."""
        cls = draw.pick(WELL_FORMED_STAMPS if well_formed else STAMPS)
        if cls == 'max':
            return Time(sec=INT32_MAX, nanosec=draw.pick((0, NS - 1, NS, UINT32_MAX))), cls
        if cls == 'negative':
            return Time(sec=draw.int(INT32_MIN, -1), nanosec=draw.int(0, NS - 1)), cls
        past = self.clock_ns - round(PAST_S * NS)
        ns = {'past': lambda: self.on_grid(draw, 0, past - self.grid_ns),
              'future': lambda: self.on_grid(draw, self.clock_ns + round(FUTURE_S * NS),
                                             self.clock_ns + round(2 * FUTURE_S * NS)),
              'beyond_end': lambda: self.end_ns + self.grid_ns * draw.int(1, 100),
              'far': lambda: self.on_grid(draw, 10 ** 6 * NS, 10 ** 9 * NS)}[cls]()
        if draw.chance(0.2):
            ns += draw.int(1, self.grid_ns - 1)
        sec, nanosec = divmod(ns + EPOCH_NS, NS)
        if draw.chance(0.2):
            sec, nanosec = sec - 1, nanosec + NS
        return Time(sec=sec, nanosec=nanosec), cls


# --- who reads what, and what each one counts ----------------------------------------------
@dataclass(frozen=True)
class Subscriber:
    """A node's reading of one topic, as its promise says it counts a fuzzed message.

    :param grid_ns: it looks only at stamps on this grid (guidance's period, the monitor's
        sample): the rest is none of its business, not a rejection.
    :param judged: it looks only at stamps it has not judged yet (the monitor: the past is
        dropped unread).
    :param gated: a trust gate refuses every message of this client, before parsing
        (``untrusted``), those ``claims`` says are the trusted node's (all by default).
    :param lossy: a depth-1 reader (rclpy's best-effort /clock time source, the monitor's
        ``alive`` topics): a message may be replaced before it is seen, so its counts are at
        most the ones sent.
    """

    node: str
    grid_ns: int = 0
    judged: bool = False
    gated: bool = False
    claims: Callable[[Any], bool] | None = None
    lossy: bool = False

    def expect(self, fuzzed: Fuzzed, ns: int, cls: str) -> str | None:
        """The kind this node counts the message as; None: not a rejection."""
        if self.gated:
            return 'untrusted' if self.claims is None or self.claims(fuzzed.msg) else None
        if self.lossy:
            return fuzzed.kind
        if (self.grid_ns and ns % self.grid_ns) or (self.judged and cls in PAST):
            return None
        # Parsed: the defect it has, else its stamp (no node serves the ones it gets).
        return fuzzed.kind or 'stamp'


Make = Callable[[Draw, bool], Fuzzed]


@dataclass(frozen=True)
class FuzzTopic:
    """A topic the graph subscribes to, its generator and its readers; ``stamped``: the
    message has a ``header.stamp`` to draw (the /clock's own time is its content)."""

    topic: Topic
    make: Make
    subscribers: tuple[Subscriber, ...]
    stamped: bool = True


@dataclass(frozen=True)
class Plan:
    """What to fuzz on one graph: its topics, the nodes whose counts are read, the clock."""

    graph: str
    topics: tuple[FuzzTopic, ...]
    nodes: tuple[str, ...]
    clock: Topic
    stamps: Stamps          # where stamps fall, at clock 0

    def topic(self, name: str) -> FuzzTopic:
        return next(t for t in self.topics if t.topic.name == name)


def _with(make: Callable[..., Fuzzed], *args: Any, **kwargs: Any) -> Make:
    return lambda draw, invalid: make(draw, *args, invalid=invalid, **kwargs)


def sim_time_nodes() -> tuple[str, ...]:
    """The episode's nodes on sim time: each reads /clock through rclpy's time source."""
    return tuple(node.node_name for node in EPISODE_GRAPH
                 if ('use_sim_time', True) in node.parameters and not node.recording)


def watched_nodes() -> tuple[str, ...]:
    """The nodes whose ``episode/alive`` topic the monitor subscribes to (its parameter)."""
    from episode_loop.episode_monitor_node import PARAMS
    return tuple(next(p.default for p in PARAMS if p.name == 'watch_nodes'))


def motion_plan(setup: EpisodeSetup, names: Sequence[str]) -> Plan:
    """Every topic a node of the motion-synchronisation graph subscribes to."""
    def grid(seconds: float) -> int:
        return round(seconds * NS)

    nav, ctc = Subscriber('nav_noise'), Subscriber('ctc_controller')
    tf = Subscriber('state_publisher')
    guidance = Subscriber('guidance', grid_ns=grid(setup.guidance.period))
    sample = Subscriber('episode_monitor', grid_ns=grid(setup.monitor.period), judged=True)
    check = replace(sample, grid_ns=grid(setup.monitor.check_period))
    state = _with(joint_state, names)
    topics = (
        FuzzTopic(T.JOINT_STATES, state, (nav, check, tf)),
        FuzzTopic(T.BASE_ODOM, odometry, (nav, sample, tf)),
        FuzzTopic(T.EE_POSE, pose, (sample,)),
        FuzzTopic(T.TARGET_ODOM, odometry, (nav, tf)),
        FuzzTopic(T.GRASP_POSE, pose, (nav, sample, tf)),
        FuzzTopic(T.NAV_JOINT_STATES, state, (guidance, ctc)),
        FuzzTopic(T.NAV_BASE_ODOM, odometry, (guidance, ctc)),
        FuzzTopic(T.NAV_TARGET_ODOM, odometry, (guidance,)),
        FuzzTopic(T.NAV_GRASP_POSE, pose, (guidance,)),
        FuzzTopic(T.SETPOINT, _with(segment, names), (Subscriber('ctc_controller', gated=True),)),
        FuzzTopic(T.JOINT_EFFORT, _with(joint_state, names, role='effort'),
                  (Subscriber('plant_sim', gated=True),)),
        FuzzTopic(T.BASE_WRENCH, wrench, (Subscriber('plant_sim', gated=True),)),
        FuzzTopic(T.STATUS, status, (Subscriber('plant_sim', gated=True,
                                                claims=claims_monitor),)),
        FuzzTopic(T.CLOCK, clock, (Subscriber('target_sim', gated=True),
                                   *(Subscriber(node, lossy=True) for node in sim_time_nodes())),
                  stamped=False),
        *(FuzzTopic(T.alive(node), empty,
                    (Subscriber('episode_monitor', gated=True, lossy=True),),
                    stamped=False) for node in watched_nodes()),
    )
    nodes = tuple(node.node_name for node in EPISODE_GRAPH if not node.recording)
    return Plan('motion_sync', topics, nodes, T.CLOCK,
                Stamps(0, grid(setup.guidance.period), grid(setup.monitor.duration)))


def docking_plan(episode: Any) -> Plan:
    """Every topic a node of the docking graph subscribes to (``episode``: its
    ``DockingEpisode``)."""
    from multi_agent_docking.core.config import N_AGENTS
    from multi_agent_docking.graph import DOCKING_GRAPH
    from multi_agent_docking.ros import topics as D

    period = round(episode.task.period * NS)
    guidance = [Subscriber(f'docking_guidance_{i}', grid_ns=period) for i in range(N_AGENTS)]
    topics = (
        *(FuzzTopic(D.chaser_state(i), planar_odometry, (Subscriber('comm_link'), guidance[i]))
          for i in range(N_AGENTS)),
        FuzzTopic(D.TARGET, planar_odometry, tuple(guidance)),
        *(FuzzTopic(D.heard(i, j), planar_odometry, (guidance[i],))
          for i in range(N_AGENTS) for j in range(N_AGENTS) if j != i),
        *(FuzzTopic(D.command(i), wrench, (Subscriber('docking_plant', gated=True),))
          for i in range(N_AGENTS)),
    )
    nodes = tuple(node.node_name for node in DOCKING_GRAPH if not node.recording)
    return Plan('docking', topics, nodes, D.CLOCK, Stamps(0, period, episode.task.steps * period))


# --- the nodes' processes -------------------------------------------------------------------
@dataclass(frozen=True)
class ProcessStats:
    """Of one node's process: resident and peak memory (MiB), its log's lines, and the
    ``rejecting ... (kind)`` lines by kind."""

    rss_mib: float
    peak_mib: float
    log_lines: int
    rejecting: dict[str, int]
    alive: bool


def process_stats(pid: int, log: Path) -> ProcessStats:
    memory, alive = {}, False
    try:
        for line in Path(f'/proc/{pid}/status').read_text().splitlines():
            key, _, value = line.partition(':')
            if key in ('VmRSS', 'VmHWM'):
                memory[key] = int(value.split()[0]) / 1024
            if key == 'State':
                alive = not value.strip().startswith(('Z', 'X'))
    except OSError:
        pass
    text = log.read_text(errors='replace') if log.is_file() else ''
    rejecting = Counter(re.findall(r'rejecting \S+ messages? \((\w+)\)', text))
    return ProcessStats(memory.get('VmRSS', 0.0), memory.get('VmHWM', 0.0),
                        text.count('\n'), dict(rejecting), alive)


def graph_stats(graph: EpisodeGraph) -> dict[str, ProcessStats]:
    return {name: process_stats(pid, graph.run_dir / f'{name}.log')
            for name, pid in graph.pids.items()}


# --- the report -----------------------------------------------------------------------------
@dataclass
class Report:
    """What one fuzz did and found; ``failures`` empty when every property held."""

    graph: str
    sent: Counter[str] = field(default_factory=Counter)            # topic -> messages
    labels: Counter[str] = field(default_factory=Counter)          # what was done -> messages
    expected: dict[str, Counter[str]] = field(default_factory=lambda: defaultdict(Counter))
    observed: dict[str, dict[str, int]] = field(default_factory=dict)
    floods: dict[str, float] = field(default_factory=dict)          # topic -> seconds per 1000
    lossy: set[tuple[str, str]] = field(default_factory=set)        # (node, key) at most
    before: dict[str, ProcessStats] = field(default_factory=dict)
    halfway: dict[str, ProcessStats] = field(default_factory=dict)
    after: dict[str, ProcessStats] = field(default_factory=dict)
    wall: float = 0.0
    fuzz_wall: float = 0.0
    gates: list[GateReport] = field(default_factory=list)
    failures: list[str] = field(default_factory=list)

    def lines(self) -> Iterator[str]:
        total = sum(self.sent.values())
        yield (f'{self.graph}: {total} messages to {len(self.sent)} topics in '
               f'{self.fuzz_wall:.1f} s of fuzzing ({total / max(self.fuzz_wall, 1e-9):.0f}/s), '
               f'episode {self.wall:.1f} s wall')
        for topic, count in sorted(self.sent.items()):
            flood = (f', a flood of {FLOOD} in {self.floods[topic]:.2f} s'
                     if topic in self.floods else '')
            yield f'  sent {topic}: {count}{flood}'
        yield '  rejected by node and kind (observed / expected; lossy: at most):'
        for node in sorted(set(self.expected) | set(self.observed)):
            parts = []
            for lossy in (False, True):
                kinds = _by_kind(self._keys(node, self.observed.get(node, {}), lossy))
                wanted = _by_kind(self._keys(node, self.expected.get(node, {}), lossy))
                parts += [f'{kind} {kinds.get(kind, 0)}/{wanted.get(kind, 0)}'
                          + (' (lossy)' if lossy else '')
                          for kind in sorted(set(kinds) | set(wanted))]
            yield f'    {node}: {", ".join(parts) or "none"}'
        yield '  nodes (log lines, RSS MiB, peak MiB: before -> halfway through -> after):'
        for node in sorted(self.after):
            stats = [s for s in (self.before.get(node), self.halfway.get(node),
                                 self.after[node]) if s is not None]
            yield (f'    {node}: log {" -> ".join(str(s.log_lines) for s in stats)}, RSS '
                   f'{" -> ".join(f"{s.rss_mib:.0f}" for s in stats)}, peak '
                   f'{" -> ".join(f"{s.peak_mib:.0f}" for s in stats)}')
        for gate in self.gates:
            yield from gate.lines()
        yield f'  mutations: {dict(self.labels.most_common(12))}'
        yield ('  PASS: every property held' if not self.failures
               else f'  FAIL: {len(self.failures)} properties failed')
        for failure in self.failures:
            yield f'    - {failure}'

    def _keys(self, node: str, keys: dict[str, int], lossy: bool) -> dict[str, int]:
        """The counts of ``node`` at its lossy readers (or at the others)."""
        return {key: n for key, n in keys.items() if ((node, key) in self.lossy) == lossy}


def _by_kind(keys: dict[str, int]) -> Counter[str]:
    """``rejected.<topic>.<kind>`` counts summed by kind."""
    totals: Counter[str] = Counter()
    for key, count in keys.items():
        topic_kind = key.removeprefix('rejected.')
        if '.' in topic_kind:
            totals[topic_kind.rsplit('.', 1)[1]] += count
    return totals


# --- layer 1: through the graph -------------------------------------------------------------
class GraphFuzzer(GraphClient):
    """The client that sends the fuzz to a running graph and checks its counts."""

    def __init__(self, domain_id: int, plan: Plan, seed: int) -> None:
        super().__init__(domain_id, 'graph_fuzzer', nodes=plan.nodes, clock=plan.clock)
        self.plan = plan
        self.draw = Draw(seed)
        self.publishers = {t.topic.name: T.publisher(self.node, t.topic) for t in plan.topics}
        self.report = Report(plan.graph)
        self.lossy = self.report.lossy

    def matched(self) -> bool:
        """Every reader of every fuzzed topic has matched this client's publisher."""
        return all(self.publishers[t.topic.name].get_subscription_count()
                   >= len({s.node for s in t.subscribers})
                   for t in self.plan.topics)

    def prepare(self, fuzz_topic: FuzzTopic, stamps: Stamps) -> Any:
        """One message for ``fuzz_topic``, well-formed one time in four, with what each of its
        readers counts it as booked."""
        fuzzed = fuzz_topic.make(self.draw, not self.draw.chance(0.25))
        ns, cls = 0, 'content'
        if fuzz_topic.stamped:
            fuzzed.msg.header.stamp, cls = stamps.draw(self.draw, fuzzed.kind is None)
            ns = ns_from_stamp(fuzzed.msg.header.stamp)
        report = self.report
        report.sent[fuzz_topic.topic.name] += 1
        report.labels[fuzzed.label] += 1
        for subscriber in fuzz_topic.subscribers:
            kind = subscriber.expect(fuzzed, ns, cls)
            if kind is not None:
                key = f'rejected.{fuzz_topic.topic.name}.{kind}'
                report.expected[subscriber.node][key] += 1
                if subscriber.lossy:
                    self.lossy.add((subscriber.node, key))
        return fuzzed.msg

    def send(self, fuzz_topic: FuzzTopic, stamps: Stamps) -> None:
        self.publishers[fuzz_topic.topic.name].publish(self.prepare(fuzz_topic, stamps))

    def stamps(self) -> Stamps:
        return replace(self.plan.stamps, clock_ns=self.clock_ns)

    def drain(self, most: int = 50) -> None:
        """Serve what is ready (up to ``most`` callbacks): one ``spin_once`` serves one, and the
        nodes' statuses queued ahead of /clock left the clock seconds stale under load, so a
        'future' stamp could be the monitor's past by the time it came (counted as nothing)."""
        for _ in range(most):
            self.executor.spin_once(timeout_sec=0.0)

    def counted(self) -> bool:
        """Each node has counted at least what it was sent (the lossy readers aside)."""
        return all(self.counts[node][key] >= count
                   for node, keys in self.report.expected.items()
                   for key, count in keys.items() if (node, key) not in self.lossy)

    def shortfall(self) -> str:
        short = [f'{node} {key} {self.counts[node][key]}/{count}'
                 for node, keys in self.report.expected.items() for key, count in keys.items()
                 if (node, key) not in self.lossy and self.counts[node][key] < count]
        return '; '.join(short[:8]) + (f' (+{len(short) - 8})' if len(short) > 8 else '')

    def settle(self, timeout: float, ended: Callable[[], str]) -> bool:
        """Every publisher acknowledged and every count in; False (and a failure) if not in
        ``timeout`` wall seconds or the episode ends first."""
        for publisher in self.publishers.values():
            publisher.wait_for_all_acked(Duration(seconds=timeout))
        deadline = time.monotonic() + timeout
        while not self.counted():
            if ended() or time.monotonic() > deadline:
                self.report.failures.append(
                    f'counts not in ({ended() or f"{timeout:g} s"}): {self.shortfall()}')
                return False
            self.executor.spin_once(timeout_sec=0.01)
        return True

    def flood(self, fuzz_topic: FuzzTopic, tries: int = 3) -> None:
        """:data:`FLOOD` messages on one topic within a second: made first, then sent in
        bursts of :data:`FLOOD_BURST` 40 ms apart (its readers drain them in between: a burst
        of all 1000 at once overflows their history, and real messages with it). On a loaded
        machine that took longer than a second it goes again (up to ``tries`` floods)."""
        name = fuzz_topic.topic.name
        for _ in range(tries):
            stamps = self.stamps()
            messages = [self.prepare(fuzz_topic, stamps) for _ in range(FLOOD)]
            publisher = self.publishers[name]
            started = time.monotonic()
            for burst in range(FLOOD // FLOOD_BURST):
                time.sleep(max(0.0, started + 0.04 * burst - time.monotonic()))
                for msg in messages[burst * FLOOD_BURST:(burst + 1) * FLOOD_BURST]:
                    publisher.publish(msg)
            seconds = time.monotonic() - started
            self.report.floods[name] = min(seconds, self.report.floods.get(name, seconds))
            if seconds < 1.0:
                return
        self.report.failures.append(f'no flood on {name} within a second in {tries} tries '
                                    f'(the fastest: {self.report.floods[name]:.2f} s)')

    def fuzz(self, per_topic: int, floods: Iterable[str], batch: int, deadline: float,
             ended: Callable[[], str], halfway: Callable[[], None] = lambda: None) -> None:
        """A flood on each of ``floods``, then ``per_topic`` messages to every topic, ``batch``
        per topic at a time; each flood or batch counted before the next; ``halfway()`` once
        half of them are."""
        started = time.monotonic()
        floods = tuple(floods)
        for k, name in enumerate(floods):
            if self._go_on(deadline, f'{k} of {len(floods)} floods'):
                self.flood(self.plan.topic(name))
                self.settle(30.0, ended)
        sent = 0
        while sent < per_topic and self._go_on(deadline, f'{sent} of {per_topic} per topic'):
            n = min(batch, per_topic - sent)
            for i in range(n):
                if i % 10 == 0:         # the newest clock: the future stays ahead of the graph
                    self.drain()
                    stamps = self.stamps()
                for fuzz_topic in self.plan.topics:
                    self.send(fuzz_topic, stamps)
            half = sent < per_topic / 2 <= sent + n
            sent += n
            if not self.settle(30.0, ended):
                break
            if half:
                halfway()
        self.report.fuzz_wall = time.monotonic() - started

    def _go_on(self, deadline: float, progress: str) -> bool:
        """No failure yet, within the time limit and before the episode's last seconds (else
        a failure saying how far it got: ``progress``)."""
        if self.report.failures:
            return False
        stamps = self.plan.stamps
        if time.monotonic() > deadline:
            self.report.failures.append(f'time limit: {progress} sent')
        elif self.clock_ns > stamps.end_ns - round(2 * FUTURE_S * NS) - stamps.grid_ns:
            self.report.failures.append(f'the episode is too short: {progress} sent before '
                                        'its last seconds')
        return not self.report.failures

    def check_counts(self) -> None:
        """Exactly what was expected, by node, topic and kind (at most that at a lossy
        reader, and at least one where any was sent)."""
        deadline = time.monotonic() + 1.0      # a last status, 0.1 s after a count changed
        while time.monotonic() < deadline:
            self.executor.spin_once(timeout_sec=0.02)
        report = self.report
        report.observed = {node: {key: count for key, count in counts.items()
                                  if key.startswith('rejected.')}
                           for node, counts in self.counts.items()}
        for node in sorted(set(report.expected) | set(report.observed)):
            wanted, got = report.expected.get(node, Counter()), report.observed.get(node, {})
            for key in sorted(set(wanted) | {k for k in got if k.count('.') >= 2}):
                want, have = wanted.get(key, 0), got.get(key, 0)
                lossy = (node, key) in self.lossy
                if (lossy and not 0 < have <= want) or (not lossy and have != want):
                    report.failures.append(f'{node} counted {have} {key}, expected '
                                           f'{"1.." if lossy else ""}{want}')


def check_processes(report: Report, alive: bool) -> None:
    """Every node alive after the fuzz (where the episode has not ended: ``alive``); its log
    grown by a few lines per kind it rejected, each kind's ``rejecting`` line once; its memory
    within :data:`MEMORY_GROWTH_MIB`."""
    for node, after in report.after.items():
        before = report.before.get(node)
        if not after.alive and alive:
            report.failures.append(f'{node} is not alive after the fuzz')
        if before is None or not after.alive:
            continue
        kinds = _by_kind(report.observed.get(node, {}))
        grown = after.log_lines - before.log_lines
        if grown > LOG_LINES_PER_KIND * len(kinds) + LOG_LINES_EXTRA:
            report.failures.append(f'{node} logged {grown} lines for {len(kinds)} kinds')
        repeated = {kind: n for kind, n in after.rejecting.items() if n > 1}
        if repeated:
            report.failures.append(f'{node} logged a kind more than once: {repeated}')
        if after.rss_mib - before.rss_mib > MEMORY_GROWTH_MIB:
            report.failures.append(f'{node} grew by {after.rss_mib - before.rss_mib:.0f} MiB')
        halfway = report.halfway.get(node)
        if halfway is not None and after.rss_mib - halfway.rss_mib > MEMORY_LATE_GROWTH_MIB:
            report.failures.append(f'{node} grew by {after.rss_mib - halfway.rss_mib:.0f} MiB '
                                   'over the second half of the fuzz: it does not level off')


def fuzz_graph(graph: EpisodeGraph, plan: Plan, *, seed: int, per_topic: int,
               floods: Sequence[str], time_limit: float, start_ns: int, batch: int = 100,
               reference: Callable[[GraphResult], list[str]]) -> Report:
    """Run ``graph``'s episode, fuzz it from ``start_ns`` of sim time on, check every property
    (``reference(outcome)``: how the episode differs from the in-process one)."""
    from hostile import EpisodeRun

    started = time.monotonic()
    run = EpisodeRun(graph, timeout=time_limit + 120.0)
    fuzzer = GraphFuzzer(graph.domain_id, plan, seed)
    report = fuzzer.report
    try:
        fuzzer.spin_until(lambda: fuzzer.clock_ns >= start_ns and fuzzer.matched(),
                          started + 120.0, 'the graph to get going and every reader to match',
                          run.ended)
        report.before = graph_stats(graph)

        def halfway() -> None:
            report.halfway = graph_stats(graph)

        fuzzer.fuzz(per_topic, floods, batch, started + time_limit, run.ended, halfway)
        report.after = graph_stats(graph)
        over = run.ended()            # by a verdict: its nodes were stopped, none died
        fuzzer.check_counts()
        check_processes(report, alive=not over.startswith('verdict'))
        outcome = run.join(timeout=time_limit + 120.0)
    finally:
        fuzzer.close()
    if outcome is None:
        report.failures.append('the episode did not end')
    else:
        report.wall = outcome.wall
        report.failures += reference(outcome)
    return report


# --- layer 2: behind the gates, in process --------------------------------------------------
@dataclass
class GateReport:
    """One gated node's parser fuzzed in process: messages by topic, its counts, and what
    went wrong."""

    node: str
    sent: Counter[str] = field(default_factory=Counter)
    counted: Counter[str] = field(default_factory=Counter)
    accepted: int = 0
    steps: int = 0
    slowest: float = 0.0
    failures: list[str] = field(default_factory=list)

    def lines(self) -> Iterator[str]:
        sent = ', '.join(f'{topic} {n}' for topic, n in sorted(self.sent.items()))
        yield (f'  behind the gate, {self.node}: {sent}; rejected {dict(self.counted)}, '
               f'accepted {self.accepted}, steps {self.steps}, slowest message '
               f'{self.slowest * 1e3:.1f} ms')


class _Hung(Exception):
    pass


@contextmanager
def _at_most(seconds: float) -> Iterator[None]:
    """Raise :class:`_Hung` in the main thread after ``seconds`` of wall time."""
    def hung(signum: int, frame: Any) -> None:
        raise _Hung

    previous = signal.signal(signal.SIGALRM, hung)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


class Bench:
    """Nodes built in this process on a domain of their own; messages handed to the callback
    of a node's subscription to a topic (the callback a trusted subscription calls with what
    it admitted)."""

    def __init__(self) -> None:
        os.environ.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
        self.context = rclpy.Context()
        rclpy.init(context=self.context, domain_id=fresh_domain_id())
        self.executor = SingleThreadedExecutor(context=self.context)
        self.nodes: list[Any] = []

    def add(self, node: Any) -> Any:
        self.nodes.append(node)
        self.executor.add_node(node)
        return node

    def helper(self, name: str) -> Any:
        return self.add(rclpy.create_node(name, context=self.context))

    def spin_until(self, condition: Callable[[], bool], timeout: float = 10.0) -> bool:
        deadline = time.monotonic() + timeout
        while not condition() and time.monotonic() < deadline:
            self.executor.spin_once(timeout_sec=0.02)
        return condition()

    def deliver(self, report: GateReport, node: Any, topic: Topic, msg: Any) -> None:
        """``msg`` to ``node``'s callback for ``topic``; an exception or a hang is a failure."""
        name = f'/{topic.name}'.replace('//', '/')
        sub = next(s for s in node.subscriptions if s.topic_name == name)
        data = serialize_message(msg)
        taken = data if sub.raw else deserialize_message(data, topic.type)
        callback = sub.callback
        report.sent[topic.name] += 1
        started = time.perf_counter()
        try:
            with _at_most(5.0):
                callback(taken)
        except _Hung:
            report.failures.append(f'{report.node} hung over 5 s on a {topic.name} message')
        except Exception as error:        # any escape would kill the node
            report.failures.append(f'{report.node} raised {error!r} on a {topic.name} message')
        report.slowest = max(report.slowest, time.perf_counter() - started)

    def close(self) -> None:
        self.executor.shutdown()
        for node in self.nodes:
            node.destroy_node()
        rclpy.try_shutdown(context=self.context)


def in_bench(fuzz: Callable[..., GateReport], *args: Any) -> GateReport:
    """``fuzz(bench, *args)`` on a :class:`Bench` of its own."""
    bench = Bench()
    try:
        return fuzz(bench, *args)
    finally:
        bench.close()


def params(**values: Any) -> list[Parameter]:
    return [Parameter(name, value=value) for name, value in values.items()]


def _check_delta(report: GateReport, before: Counter[str], after: Counter[str],
                 expected: str | None, what: str, allowed: Iterable[str] = ()) -> None:
    """The counts grew by one of ``expected`` (nothing, for None), others only in
    ``allowed``."""
    delta = Counter({kind: after[kind] - before[kind] for kind in after
                     if after[kind] != before[kind]})
    want = Counter({expected: 1}) if expected else Counter()
    extra = {kind: n for kind, n in (delta - want).items() if kind not in allowed}
    if extra or any(delta[kind] < n for kind, n in want.items()):
        report.failures.append(f'{report.node}: {what} counted {dict(delta)}, expected '
                               f'{dict(want)}')
    if expected:
        report.counted[expected] += 1
    else:
        report.accepted += 1


def _timed_stamp(draw: Draw, stamps: Stamps, current_ns: int) -> tuple[Time, int]:
    """The node's current tick one time in two, else any stamp of :class:`Stamps`."""
    stamp = (stamp_from_ns(current_ns) if draw.chance(0.5)
             else stamps.draw(draw, False)[0])
    return stamp, ns_from_stamp(stamp)


def fuzz_plant(bench: Bench, episode_file: Path, draw: Draw, names: Sequence[str],
               messages: int) -> GateReport:
    """plant_sim's efforts, base wrench and status parsers: every message is counted as its
    defect or its stamp (only the current tick's are taken), or taken; every step integrates
    finite efforts within the actuator limits."""
    from space_manipulator_dynamics.plant_sim_node import PlantSimNode

    report = GateReport('plant_sim')
    controller = bench.helper('ctc_controller')      # the plant starts once the controller is
    T.publisher(controller, T.JOINT_EFFORT)
    plant = bench.add(PlantSimNode(context=bench.context, parameter_overrides=params(
        episode_file=str(episode_file), start_delay=0.0)))
    if not bench.spin_until(lambda: plant._started):
        report.failures.append('plant_sim did not start')
        return report
    core, limits, base = plant._plant, plant._joint_limits, plant._base_limits
    step = core.step

    def checked_step(joint: np.ndarray, wrench_: np.ndarray) -> None:
        efforts = np.concatenate((joint, wrench_))
        if not np.all(np.isfinite(efforts)) or np.any(np.abs(joint) > limits) or (
                base is not None and np.any(np.abs(wrench_) > base)):
            report.failures.append(f'plant_sim integrated {efforts.tolist()}')
        step(joint, wrench_)
        report.steps += 1

    core.step = checked_step
    dt_ns = plant._dt_ns
    counts = plant.rejections.counts
    for _ in range(messages):
        for topic, make in ((T.JOINT_EFFORT, _with(joint_state, names, role='effort')),
                            (T.BASE_WRENCH, wrench)):
            fuzzed = make(draw, not draw.chance(0.4))
            stamps = Stamps(plant._tick * dt_ns, dt_ns, 10 ** 6 * NS)
            fuzzed.msg.header.stamp, ns = _timed_stamp(draw, stamps, plant._tick * dt_ns)
            expected = 'stamp' if ns != plant._tick * dt_ns else fuzzed.kind
            before = Counter(counts)
            bench.deliver(report, plant, topic, fuzzed.msg)
            _check_delta(report, before, counts, expected, f'{fuzzed.label} on {topic.name}',
                         allowed=('diverged',))
    for _ in range(messages):
        fuzzed = status(draw, True)
        wanted = Counter(_judged_kind(next((v.value for v in s.values if v.key == 't'), '0'))
                         for s in fuzzed.msg.status if s.name == 'episode_monitor')
        wanted.pop(None, None)
        before = Counter(counts)
        bench.deliver(report, plant, T.STATUS, fuzzed.msg)
        delta = Counter({kind: counts[kind] - before[kind] for kind in counts})
        if +delta != wanted:
            report.failures.append(f'plant_sim counted {dict(+delta)} of a status, expected '
                                   f'{dict(wanted)}')
        report.counted.update(+delta)
    if not np.all(np.isfinite(core.q)) or not np.all(np.isfinite(core.v)):
        report.failures.append('plant_sim state is not finite')
    return report


def _judged_kind(text: str) -> str | None:
    """How the plant counts the monitor's ``t``: ``nan`` if it is no finite number, ``stamp``
    if it is no sim time (negative, or more seconds than an int32 holds), else not at all."""
    try:
        seconds = float(text)
    except ValueError:
        return 'nan'
    if not math.isfinite(seconds):
        return 'nan'
    return None if 0 <= seconds < 2 ** 31 else 'stamp'


def fuzz_controller(bench: Bench, episode_file: Path, draw: Draw, names: Sequence[str],
                    messages: int, setpoint_ns: int) -> GateReport:
    """ctc_controller's set-point parser: counted as its defect or its stamp (off the grid,
    before the next tick, past the horizon), or kept; then ticks served with what was kept
    give finite efforts within the limits."""
    from ctc_controller.ctc_controller_node import CtcControllerNode
    from spacegnc_util.ros.conversions import joint_state_msg, odometry_msg

    report = GateReport('ctc_controller')
    ctc = bench.add(CtcControllerNode(context=bench.context, parameter_overrides=params(
        episode_file=str(episode_file))))
    counts = ctc.rejections.counts
    horizon_ns = ctc._horizon_ns
    stamps = Stamps(0, setpoint_ns, 10 ** 6 * NS)
    for _ in range(messages):
        fuzzed = segment(draw, names, not draw.chance(0.4))
        if draw.chance(0.5):
            ns = setpoint_ns * draw.int(0, horizon_ns // setpoint_ns)
            fuzzed.msg.header.stamp = stamp_from_ns(ns)
        else:
            fuzzed.msg.header.stamp = stamps.draw(draw, False)[0]
            ns = ns_from_stamp(fuzzed.msg.header.stamp)
        kept = 0 <= ns <= horizon_ns and ns % setpoint_ns == 0
        before = Counter(counts)
        bench.deliver(report, ctc, T.SETPOINT, fuzzed.msg)
        _check_delta(report, before, counts, fuzzed.kind or (None if kept else 'stamp'),
                     f'{fuzzed.label} set-point')
    compute = ctc._controller.compute

    def checked(*args: Any) -> Any:
        efforts = compute(*args)
        torque, base = efforts.joint_torque, efforts.base_wrench
        if not (np.all(np.isfinite(torque)) and np.all(np.isfinite(base))):
            report.failures.append(f'ctc_controller computed {torque.tolist()}, '
                                   f'{base.tolist()}')
        report.steps += 1
        return efforts

    ctc._controller.compute = checked
    q0 = np.zeros(len(names))
    pose0 = np.array([0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0])
    for k in range(horizon_ns // ctc._tick_ns):
        ns = k * ctc._tick_ns
        bench.deliver(report, ctc, T.NAV_JOINT_STATES, joint_state_msg(ns, names, q0, q0))
        bench.deliver(report, ctc, T.NAV_BASE_ODOM,
                      odometry_msg(ns, 'world', 'base', pose0, np.zeros(6)))
    return report


def fuzz_target(bench: Bench, episode_file: Path, draw: Draw, messages: int) -> GateReport:
    """target_sim's /clock: any clock is taken or counted in bounded time (one that would have
    it step past its horizon is a ``stamp``); the target stays finite."""
    from target_sim.target_sim_node import TargetSimNode

    report = GateReport('target_sim')
    target = bench.add(TargetSimNode(context=bench.context, parameter_overrides=params(
        episode_file=str(episode_file))))
    counts = target.rejections.counts
    period, horizon = target._period_ns, target._horizon_ns
    for _ in range(messages):
        fuzzed = clock(draw, True)
        if draw.chance(0.5):        # the plant's next clocks
            ns = target._next_ns + period * draw.int(-2, 3)
            fuzzed = Fuzzed(Clock(clock=stamp_from_ns(ns)), None, 'next')
        ns, next_ns = ns_from_stamp(fuzzed.msg.clock), target._next_ns
        expected = 'stamp' if ns > next_ns + horizon else None
        before = Counter(counts)
        bench.deliver(report, target, T.CLOCK, fuzzed.msg)
        _check_delta(report, before, counts, expected, f'/clock {ns} ns')
        report.steps += max(0, (target._next_ns - next_ns) // period)
    if not np.all(np.isfinite(target._target.q)):
        report.failures.append('target_sim state is not finite')
    return report


def fuzz_docking_plant(bench: Bench, episode_file: Path, draw: Draw,
                       messages: int) -> GateReport:
    """docking_plant's command parser: counted as its defect or its stamp (only the current
    step's are taken), or taken; the chasers stay finite."""
    from multi_agent_docking.core.config import N_AGENTS
    from multi_agent_docking.docking_plant_node import DockingPlantNode
    from multi_agent_docking.ros import topics as D

    report = GateReport('docking_plant')
    plant = bench.add(DockingPlantNode(context=bench.context, parameter_overrides=params(
        episode_file=str(episode_file), min_publishers=0)))
    counts, core = plant.rejections.counts, plant._plant
    step_ns = core.task.substeps * plant._dt_ns
    for _ in range(messages):
        i = draw.int(0, N_AGENTS - 1)
        fuzzed = wrench(draw, not draw.chance(0.4))
        current = core.k * step_ns
        fuzzed.msg.header.stamp, ns = _timed_stamp(draw, Stamps(current, step_ns, 10 ** 6 * NS),
                                                   current)
        expected = None if core.finished else fuzzed.kind or (None if ns == current
                                                              else 'stamp')
        k, before = core.k, Counter(counts)
        bench.deliver(report, plant, D.command(i), fuzzed.msg)
        _check_delta(report, before, counts, expected, f'{fuzzed.label} command {i}')
        report.steps += core.k - k
    for name in ('position', 'velocity', 'theta', 'rate'):
        if not bool(np.all(np.isfinite(getattr(core, name).numpy()))):
            report.failures.append(f'docking_plant {name} is not finite')
    return report


# --- the two graphs -------------------------------------------------------------------------
#: Where the CI sample floods (1000 messages in under a second): the topic with the most
#: readers that parse it.
FLOOD_TOPIC = {'motion_sync': T.JOINT_STATES.name, 'docking': 'docking/chaser_0/odom'}


@dataclass(frozen=True)
class Options:
    """One fuzz run: ``per_topic`` messages to every topic (and as many to each gated parser),
    a flood on each of ``floods`` (every topic when None), ``duration`` sim seconds of episode,
    at most ``time_limit`` wall seconds of fuzzing."""

    seed: int = 0
    per_topic: int = 200
    floods: tuple[str, ...] | None = ()
    duration: float = 60.0
    time_limit: float = 600.0
    batch: int = 100


def _floods(plan: Plan, options: Options) -> tuple[str, ...]:
    if options.floods is None:
        return tuple(t.topic.name for t in plan.topics)
    return options.floods


def fuzz_motion_sync(run_dir: Path, options: Options) -> Report:
    """The motion-synchronisation graph: the parity tests' near-goal episode, ``duration``
    long; compared with the same episode in process."""
    from episode_loop.core.pose_errors import Thresholds
    from episode_loop.tasks.motion_sync import episode_setup
    from episodes import differences, in_process, near_goal
    from hostile import quiet_domain_id
    from space_manipulator_dynamics.core.model import ServicerModel

    scenario = near_goal(duration=options.duration, thresholds=Thresholds(hold_time=1.0))
    setup = episode_setup(scenario)
    names = ServicerModel(scenario.servicer).joint_names
    plan = motion_plan(setup, names)
    reference = in_process(scenario)
    graph = EpisodeGraph(setup, run_dir / 'graph', domain_id=quiet_domain_id())
    report = fuzz_graph(graph, plan, seed=options.seed, per_topic=options.per_topic,
                        floods=_floods(plan, options), time_limit=options.time_limit,
                        start_ns=round((PAST_S + 1.0) * NS), batch=options.batch,
                        reference=lambda outcome: differences(outcome, reference))
    episode_file = write_episode_file(setup, run_dir / 'gates')
    draw = Draw(options.seed + 1)
    report.gates = [
        in_bench(fuzz_plant, episode_file, draw, names, options.per_topic),
        in_bench(fuzz_controller, episode_file, draw, names, options.per_topic,
                 round(setup.guidance.period * NS)),
        in_bench(fuzz_target, episode_file, draw, options.per_topic)]
    report.failures += [failure for gate in report.gates for failure in gate.failures]
    return report


#: The docking episode the fuzz runs on: the LQR on seed 6 with a docking tolerance no chaser
#: meets, run to its step limit through its collisions (so that it lasts: the plain one docks
#: at 60.8 s, in some 8 s of wall time).
DOCKING_SEED = 6


def docking_episode(duration: float) -> Any:
    from multi_agent_docking.core.config import TaskConfig
    from multi_agent_docking.core.episode import DockingEpisode

    task = TaskConfig(steps=round(duration), dock_angle_deg=1e-6)
    return DockingEpisode(seed=DOCKING_SEED, guidance='lqr', task=task, stop_on_collision=False)


def docking_differences(outcome: GraphResult, expected: dict) -> list[str]:
    """How the graph's verdict row differs from the in-process evaluation's (floats to 1e-9,
    relative)."""
    row = outcome.result
    if row is None:
        return [f'no docking verdict: {outcome.cause}']
    out = []
    for key, value in expected.items():
        got = row.get(key)
        same = (got == value or (isinstance(value, float) and isinstance(got, float) and (
            math.isclose(got, value, rel_tol=1e-9, abs_tol=1e-12)
            or (math.isnan(got) and math.isnan(value)))))
        if not same:
            out.append(f'docking {key}: graph {got!r}, in process {value!r}')
    return out


def fuzz_docking(run_dir: Path, options: Options) -> Report:
    """The docking graph (three chasers, LQR), compared with its in-process evaluation."""
    from hostile import quiet_domain_id
    from multi_agent_docking.core.episode import DockingEpisodeFile
    from multi_agent_docking.core.evaluation import evaluate
    from multi_agent_docking.core.lqr import LqrController
    from multi_agent_docking.graph import DockingGraph

    episode = docking_episode(options.duration)
    (expected,) = evaluate(LqrController(episode.task), [episode.seed], episode.task,
                           episode.comm, stop_on_collision=episode.stop_on_collision)
    plan = docking_plan(episode)
    graph = DockingGraph(DockingEpisodeFile(episode), run_dir / 'graph',
                         domain_id=quiet_domain_id())
    report = fuzz_graph(graph, plan, seed=options.seed, per_topic=options.per_topic,
                        floods=_floods(plan, options), time_limit=options.time_limit,
                        start_ns=round((PAST_S + 1.0) * NS), batch=options.batch,
                        reference=lambda outcome: docking_differences(outcome, expected))
    episode_file = write_episode_file(DockingEpisodeFile(episode), run_dir / 'gates')
    report.gates = [in_bench(fuzz_docking_plant, episode_file, Draw(options.seed + 1),
                             options.per_topic)]
    report.failures += [failure for gate in report.gates for failure in gate.failures]
    return report


GRAPHS = {'motion_sync': fuzz_motion_sync, 'docking': fuzz_docking}
