"""Measurement models: what navigation reports of a true state, sample by sample.

Paper 004 (Table X) corrupts inter-agent measurements with white noise, a bias random walk,
quantisation, a link delay and dropout; here the same five effects apply to every measured
navigation state, each quantity with its own :class:`ChannelNoise` (vectors) or
:class:`AttitudeNoise` (quaternions), grouped in :class:`NavNoiseConfig`.

One sample ``x_k`` (tick ``k``, period ``dt``) becomes, in this order:

1. measurement at tick k:  ``m_k = Q(x_k + b_k + sigma n_k)``, ``n_k ~ N(0, I)``, with the bias
   random walk ``b_0 = 0``, ``b_{k+1} = b_k + bias_sigma sqrt(dt) w_k``, ``w_k ~ N(0, I)``
   (so ``Var b_k = bias_sigma^2 k dt``: linear in time), and ``Q`` rounding to the nearest
   multiple of ``quantization`` (none when 0);
2. delay: the link is a FIFO of ``d = round(delay / dt)`` samples, so ``y_k = m_{k-d}``; until
   it has filled, the oldest sample it holds (``m_0``) comes out;
3. dropout: with probability ``dropout`` the sample is lost and the previous output is held
   (zero-order hold, as a navigation filter keeps its last estimate); the first sample is never
   dropped, there is nothing to hold yet.

Attitude (quaternions ``(x, y, z, w)``, Hamilton, unit): noise and bias are rotation vectors in
the body frame composed on the right, ``q_meas = q ⊗ Exp(b_k) ⊗ Exp(sigma n_k)``, i.e.
``R_meas = R Exp(b_k) Exp(sigma n_k)``; the bias walks additively in the rotation-vector space.
A quaternion is not quantised: rounding its components would leave the unit sphere and has no
physical sensor counterpart (quantise the measured angles upstream if one is needed).

Randomness: every channel owns its ``np.random.Generator`` (STYLE principle 4). A channel whose
parameters are all zero draws nothing and returns its input bit for bit; any other channel draws
the same numbers every sample (``2 n`` normals, then one uniform) whatever its parameters are,
so two configurations with the same seed share their random numbers (common random numbers: a
campaign varying sigma compares like with like).
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, field, fields
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike, NDArray
from spacegnc_util.core.dataclass_io import load_yaml
from spacegnc_util.core.validation import (
    require,
    require_non_negative,
    require_positive,
)

Vector = NDArray[np.float64]


# --- configuration --------------------------------------------------------------------------
def _require_probability(name: str, value: float) -> None:
    require(math.isfinite(value) and 0.0 <= value < 1.0, name,
            f'must be a probability in [0, 1), got {value!r}')


@dataclass(frozen=True)
class ChannelNoise:
    """Measurement model of one vector quantity (units of the quantity: m, m/s, rad, rad/s).

    :param sigma: white Gaussian noise standard deviation, per component.
    :param bias_sigma: bias random-walk intensity, per component, unit/sqrt(s): the bias steps
        by ``bias_sigma * sqrt(dt) * N(0, 1)`` each sample (paper 004's "bias drift fraction
        per step" ``f`` is ``bias_sigma = f * sigma / sqrt(dt)``).
    :param quantization: resolution; the measurement is rounded to the nearest multiple
        (ties to even). 0: none.
    :param delay: link delay, s, applied as ``round(delay / dt)`` whole input ticks. 0: none.
    :param dropout: probability in [0, 1) that a sample is lost (the last output is held).
    """

    sigma: float = 0.0
    bias_sigma: float = 0.0
    quantization: float = 0.0
    delay: float = 0.0
    dropout: float = 0.0

    def __post_init__(self) -> None:
        for name in ('sigma', 'bias_sigma', 'quantization', 'delay'):
            require_non_negative(name, getattr(self, name))
        _require_probability('dropout', self.dropout)

    @property
    def is_zero(self) -> bool:
        """True for perfect measurement (the channel is an exact passthrough)."""
        return not (self.sigma or self.bias_sigma or self.quantization or self.delay
                    or self.dropout)

    @property
    def variance(self) -> float:
        """Per-component variance to report as covariance: ``sigma^2 + quantization^2 / 12``.

        The white part only (noise, plus the uniform rounding error of a quantiser): the bias is
        an unknown slowly varying error a consumer cannot average away, and its variance grows
        without bound (``bias_sigma^2 t``), so it is not in the per-sample covariance.
        """
        return self.sigma ** 2 + self.quantization ** 2 / 12.0


@dataclass(frozen=True)
class AttitudeNoise:
    """Measurement model of an attitude (quaternion); rotation vectors in the body frame.

    :param sigma: white noise, rad per body axis: ``q ⊗ Exp(sigma * N(0, I3))``.
    :param bias_sigma: bias random walk, rad/sqrt(s) per axis (steps ``bias_sigma sqrt(dt)``).
    :param delay: link delay, s (whole input ticks, as :class:`ChannelNoise`).
    :param dropout: probability in [0, 1) that a sample is lost (the last output is held).

    No quantisation: see the module docstring.
    """

    sigma: float = 0.0
    bias_sigma: float = 0.0
    delay: float = 0.0
    dropout: float = 0.0

    def __post_init__(self) -> None:
        for name in ('sigma', 'bias_sigma', 'delay'):
            require_non_negative(name, getattr(self, name))
        _require_probability('dropout', self.dropout)

    @property
    def is_zero(self) -> bool:
        return not (self.sigma or self.bias_sigma or self.delay or self.dropout)

    @property
    def variance(self) -> float:
        """Per-axis variance of the attitude error, rad^2: ``sigma^2`` (bias excluded, as
        :attr:`ChannelNoise.variance`). Isotropic, so the same in body and world axes."""
        return self.sigma ** 2


@dataclass(frozen=True)
class NavNoiseConfig:
    """Measurement models of every navigation state; defaults: perfect navigation.

    Positions and attitudes are in the world frame (odometry ``frame_id``), twists in the body
    frame (``child_frame_id``), as the true-state topics carry them; a noise is added in the
    frame its quantity is expressed in.

    :param servicer_period: input period of ``servicer/joint_states`` and
        ``servicer/base/odom``, s (the plant's ``dt``): scales delays and bias steps.
    :param target_period: input period of ``target/odom`` and ``target/grasp/pose``, s (the
        target's ``period``).
    :param joint_position: arm joint angles, rad.
    :param joint_velocity: arm joint rates, rad/s.
    :param base_position: servicer base position in world, m.
    :param base_attitude: servicer base attitude.
    :param base_linear_velocity: base linear velocity in the base frame, m/s.
    :param base_angular_velocity: base angular velocity in the base frame, rad/s.
    :param target_position: target position in world, m.
    :param target_attitude: target attitude.
    :param target_linear_velocity: target linear velocity in the target frame, m/s.
    :param target_angular_velocity: target angular velocity in the target frame, rad/s.
    :param goal_position: desired end-effector (grasp) position in world, m.
    :param goal_attitude: desired end-effector attitude.
    """

    servicer_period: float = 0.01
    target_period: float = 0.1
    joint_position: ChannelNoise = field(default_factory=ChannelNoise)
    joint_velocity: ChannelNoise = field(default_factory=ChannelNoise)
    base_position: ChannelNoise = field(default_factory=ChannelNoise)
    base_attitude: AttitudeNoise = field(default_factory=AttitudeNoise)
    base_linear_velocity: ChannelNoise = field(default_factory=ChannelNoise)
    base_angular_velocity: ChannelNoise = field(default_factory=ChannelNoise)
    target_position: ChannelNoise = field(default_factory=ChannelNoise)
    target_attitude: AttitudeNoise = field(default_factory=AttitudeNoise)
    target_linear_velocity: ChannelNoise = field(default_factory=ChannelNoise)
    target_angular_velocity: ChannelNoise = field(default_factory=ChannelNoise)
    goal_position: ChannelNoise = field(default_factory=ChannelNoise)
    goal_attitude: AttitudeNoise = field(default_factory=AttitudeNoise)

    def __post_init__(self) -> None:
        require_positive('servicer_period', self.servicer_period)
        require_positive('target_period', self.target_period)

    @property
    def is_zero(self) -> bool:
        """True for perfect navigation."""
        return all(getattr(self, name).is_zero for name in CHANNELS)


# The channels in seeding order: channel i draws from child i of SeedSequence(seed).
CHANNELS = tuple(f.name for f in fields(NavNoiseConfig) if not f.name.endswith('_period'))


def load_config(path: str | Path) -> NavNoiseConfig:
    """:class:`NavNoiseConfig` from a YAML mapping of its fields; ``''``: perfect navigation.

    :raises ValueError: naming the file and the bad field.
    """
    if not str(path):
        return NavNoiseConfig()
    return load_yaml(NavNoiseConfig, path, 'config_file')


def delay_ticks(delay: float, period: float) -> int:
    """``delay`` s as a whole number of input ticks of ``period`` s (nearest)."""
    require_non_negative('delay', delay)
    require_positive('period', period)
    return round(delay / period)


# --- quaternions (x, y, z, w), Hamilton product ---------------------------------------------
def quat_multiply(a: Vector, b: Vector) -> Vector:
    """``a ⊗ b`` (4,): the rotation ``R(a) R(b)``."""
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return np.array((aw * bx + ax * bw + ay * bz - az * by,
                     aw * by - ax * bz + ay * bw + az * bx,
                     aw * bz + ax * by - ay * bx + az * bw,
                     aw * bw - ax * bx - ay * by - az * bz))


def quat_exp(rotation_vector: Vector) -> Vector:
    """Unit quaternion (4,) of the rotation ``|r|`` rad about ``r / |r|`` (``r``: (3,))."""
    angle = math.sqrt(float(rotation_vector @ rotation_vector))
    if angle < 1e-8:     # sin(a/2)/a = 1/2 - a^2/48: exact to double precision here
        return np.array((*(0.5 * rotation_vector), 1.0 - angle * angle / 8.0))
    return np.array((*(math.sin(0.5 * angle) / angle * rotation_vector),
                     math.cos(0.5 * angle)))


# --- channels -------------------------------------------------------------------------------
class _Link:
    """Delay FIFO and dropout hold, shared by the vector and attitude channels."""

    def __init__(self, ticks: int, dropout: float) -> None:
        # maxlen d + 1: after appending m_k the head is m_{k-d}, or m_0 while filling.
        self._fifo: deque[Vector] = deque(maxlen=ticks + 1)
        self._dropout = dropout
        self._last: Vector | None = None

    def transmit(self, measurement: Vector, uniform: float) -> Vector:
        self._fifo.append(measurement)
        out = self._fifo[0]
        if self._last is not None and uniform < self._dropout:
            out = self._last
        self._last = out
        return out.copy()       # callers may modify what they get; the held value stays intact


class _Channel:
    """What every channel has: its model, input period, delay/dropout link and generator."""

    def __init__(self, noise: ChannelNoise | AttitudeNoise, period: float,
                 rng: np.random.Generator) -> None:
        """:param period: input sample period, s. :param rng: this channel's own generator."""
        require_positive('period', period)
        self.noise = noise
        self.period = period
        self.delay_ticks = delay_ticks(noise.delay, period)
        self._rng = rng
        self._bias_step = noise.bias_sigma * math.sqrt(period)
        self._link = _Link(self.delay_ticks, noise.dropout)


class NoisyChannel(_Channel):
    """One vector quantity through a :class:`ChannelNoise` model, sample by sample.

    The vector size is fixed by the first sample.
    """

    def __init__(self, noise: ChannelNoise, period: float, rng: np.random.Generator) -> None:
        super().__init__(noise, period, rng)
        self._bias: Vector | None = None

    @property
    def bias(self) -> Vector | None:
        """Current bias ``b_k`` (of the next sample), or None before the first sample."""
        return None if self._bias is None else self._bias.copy()

    def push(self, x: ArrayLike) -> Vector:
        """Measure true sample ``x`` (n,) of this tick; return what navigation reports (n,)."""
        x = np.array(x, dtype=np.float64).reshape(-1)     # a copy: never aliases the caller's
        if self._bias is None:
            self._bias = np.zeros(x.size)
        elif x.size != self._bias.size:
            raise ValueError(f'sample: expected {self._bias.size} values, got {x.size}')
        if self.noise.is_zero:
            return x
        n = x.size
        normals = self._rng.standard_normal(2 * n)
        uniform = self._rng.random()
        noise = self.noise
        m = x
        if noise.sigma:
            m = m + noise.sigma * normals[:n]
        if noise.bias_sigma:
            m = m + self._bias
            self._bias = self._bias + self._bias_step * normals[n:]
        if noise.quantization:
            m = noise.quantization * np.rint(m / noise.quantization)
        return self._link.transmit(m, uniform)


class AttitudeChannel(_Channel):
    """A unit quaternion ``(x, y, z, w)`` through an :class:`AttitudeNoise` model."""

    def __init__(self, noise: AttitudeNoise, period: float, rng: np.random.Generator) -> None:
        super().__init__(noise, period, rng)
        self._bias = np.zeros(3)

    @property
    def bias(self) -> Vector:
        """Current bias rotation vector (3,), rad, body frame."""
        return self._bias.copy()

    def push(self, quaternion: ArrayLike) -> Vector:
        """Measure true attitude (4,) of this tick; return the reported one (4,).

        Unchanged bit for bit when the model is zero; otherwise renormalised to unit length.
        """
        q = np.array(quaternion, dtype=np.float64).reshape(-1)
        if q.size != 4:
            raise ValueError(f'quaternion: expected 4 values, got {q.size}')
        if self.noise.is_zero:
            return q
        normals = self._rng.standard_normal(6)
        uniform = self._rng.random()
        noise = self.noise
        m = q
        if noise.bias_sigma:
            m = quat_multiply(m, quat_exp(self._bias))
            self._bias = self._bias + self._bias_step * normals[3:]
        if noise.sigma:
            m = quat_multiply(m, quat_exp(noise.sigma * normals[:3]))
        if m is not q:
            m = m / math.sqrt(float(m @ m))
        return self._link.transmit(m, uniform)


class PoseChannel:
    """A pose ``[x, y, z, qx, qy, qz, qw]`` (7,): position and attitude channels."""

    def __init__(self, position: ChannelNoise, attitude: AttitudeNoise, period: float,
                 rngs: tuple[np.random.Generator, np.random.Generator]) -> None:
        self.position = NoisyChannel(position, period, rngs[0])
        self.attitude = AttitudeChannel(attitude, period, rngs[1])

    def push(self, xyzquat: ArrayLike) -> Vector:
        pose = np.asarray(xyzquat, dtype=np.float64).reshape(-1)
        if pose.size != 7:
            raise ValueError(f'pose: expected 7 values, got {pose.size}')
        return np.concatenate((self.position.push(pose[:3]), self.attitude.push(pose[3:])))

    @property
    def variance(self) -> Vector:
        """(6,) ``[x, y, z, rx, ry, rz]`` variances (m^2, rad^2) for a pose covariance."""
        return np.array([self.position.noise.variance] * 3 + [self.attitude.noise.variance] * 3)


class OdometryChannel:
    """Pose (7,) in world and body twist ``[v, w]`` (6,) of one body."""

    def __init__(self, position: ChannelNoise, attitude: AttitudeNoise, linear: ChannelNoise,
                 angular: ChannelNoise, period: float,
                 rngs: tuple[np.random.Generator, ...]) -> None:
        self.pose = PoseChannel(position, attitude, period, (rngs[0], rngs[1]))
        self.linear = NoisyChannel(linear, period, rngs[2])
        self.angular = NoisyChannel(angular, period, rngs[3])

    def push(self, xyzquat: ArrayLike, twist: ArrayLike) -> tuple[Vector, Vector]:
        """``(xyzquat (7,), twist (6,))`` reported for the true ones."""
        twist = np.asarray(twist, dtype=np.float64).reshape(-1)
        if twist.size != 6:
            raise ValueError(f'twist: expected 6 values, got {twist.size}')
        return self.pose.push(xyzquat), np.concatenate(
            (self.linear.push(twist[:3]), self.angular.push(twist[3:])))

    @property
    def pose_variance(self) -> Vector:
        return self.pose.variance

    @property
    def twist_variance(self) -> Vector:
        """(6,) ``[vx, vy, vz, wx, wy, wz]`` variances ((m/s)^2, (rad/s)^2), body frame."""
        return np.array([self.linear.noise.variance] * 3 + [self.angular.noise.variance] * 3)


class NavNoise:
    """Every navigation measurement of one episode: the servicer, the target and the goal.

    The node and an in-process simulation both build this from the same config and seed, so
    the two compositions report the same measurements.
    """

    def __init__(self, config: NavNoiseConfig,
                 seed: int | np.random.SeedSequence = 0) -> None:
        """:param seed: an int >= 0 or a SeedSequence (e.g. a campaign run's child); channel i
        of :data:`CHANNELS` draws from its i-th spawned child."""
        self.config = config
        sequence = seed if isinstance(seed, np.random.SeedSequence) else np.random.SeedSequence(
            seed)
        rng = dict(zip(CHANNELS, map(np.random.default_rng, sequence.spawn(len(CHANNELS))),
                       strict=True))
        c, ts, tt = config, config.servicer_period, config.target_period
        self.joint_position = NoisyChannel(c.joint_position, ts, rng['joint_position'])
        self.joint_velocity = NoisyChannel(c.joint_velocity, ts, rng['joint_velocity'])
        self.base = OdometryChannel(
            c.base_position, c.base_attitude, c.base_linear_velocity, c.base_angular_velocity,
            ts, tuple(rng[f'base_{name}'] for name in _ODOMETRY))
        self.target = OdometryChannel(
            c.target_position, c.target_attitude, c.target_linear_velocity,
            c.target_angular_velocity, tt, tuple(rng[f'target_{name}'] for name in _ODOMETRY))
        self.goal = PoseChannel(c.goal_position, c.goal_attitude, tt,
                                (rng['goal_position'], rng['goal_attitude']))

    def measure_joints(self, q: ArrayLike, qd: ArrayLike) -> tuple[Vector, Vector]:
        """Arm joint angles (n,) rad and rates (n,) rad/s as navigation reports them."""
        return self.joint_position.push(q), self.joint_velocity.push(qd)

    def measure_base(self, xyzquat: ArrayLike, twist: ArrayLike) -> tuple[Vector, Vector]:
        """Servicer base pose (7,) in world and body twist (6,)."""
        return self.base.push(xyzquat, twist)

    def measure_target(self, xyzquat: ArrayLike, twist: ArrayLike) -> tuple[Vector, Vector]:
        """Target pose (7,) in world and body twist (6,)."""
        return self.target.push(xyzquat, twist)

    def measure_goal(self, xyzquat: ArrayLike) -> Vector:
        """Desired end-effector pose (7,) in world."""
        return self.goal.push(xyzquat)


_ODOMETRY = ('position', 'attitude', 'linear_velocity', 'angular_velocity')


@dataclass(frozen=True)
class NavigationSetup:
    """What ``nav_noise`` needs for one episode (its section of the episode file).

    :param config: the measurement models.
    :param seed: seed of their noise (np.random.SeedSequence entropy), >= 0.
    """

    config: NavNoiseConfig = field(default_factory=NavNoiseConfig)
    seed: int = 0

    def __post_init__(self) -> None:
        require(self.seed >= 0, 'seed', f'must be >= 0, got {self.seed}')

    def build(self) -> NavNoise:
        return NavNoise(self.config, self.seed)
