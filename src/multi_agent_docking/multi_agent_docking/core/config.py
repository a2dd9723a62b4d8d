"""The docking task of paper 004, declared once: geometry, limits, initial conditions, reward.

Frames: every vector is in the inertial frame ``I`` of the paper (origin at the target centre,
axes fixed); angles in radians inside the code, degrees only in field names ending ``_deg``.
Tables cited are paper 004's.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

from spacegnc_util.core.validation import (
    require,
    require_non_negative,
    require_positive,
)

N_AGENTS = 3

#: Docking ports at t = 0 (Table II), m; they rotate with the target on the 1.02 m circle.
PORTS_0 = ((0.2, -1.0), (-0.2, -1.0), (0.5692, -0.846))
#: Nominal initial positions (Table IV), m.
START_POSITIONS = ((0.6, -3.3), (0.8, -2.9), (0.2, -2.9))


@dataclass(frozen=True)
class TaskConfig:
    """Plant, geometry, docking criteria (Table I), limits (Table III), ranges (Table IV).

    :param side: chaser square side, m (J = m side^2 / 6).
    :param collision_radius: target radius plus half a chaser side, m (Table II): a chaser's
        centre may come no closer to the target centre than this minus ``dock_position``
        without docking (evaluation's target collision).
    :param inter_collision: centre distance of an inter-agent collision in evaluation, m
        (r_h,inter of Table IX: the squares' circumscribed circles, 0.141 m, plus margin).
    :param dock_position: |r_rel| tolerance, m. :param dock_approach: closing speed limit, m/s.
    :param dock_lateral: lateral speed tolerance, m/s. :param dock_angle_deg: |theta_rel|, deg.
    :param max_force: per axis, N. :param max_torque: N m.
    :param period: control period, s. :param substeps: integration steps per period.
    :param steps: control steps per episode (120 s).
    :param start_spread: half-widths of the uniform initial position spread, m.
    :param speed_range: half-width of each initial velocity component, m/s.
    :param angle_range_deg: half-width of the initial attitude, deg.
    :param rate_range_deg: half-width of the initial rate, deg/s.
    :param mass: nominal chaser mass, kg. :param mass_range: half-width, kg.
    :param spin_deg: centre of the target spin rate, deg/s. :param spin_range_deg: half-width.
    """

    side: float = 0.1
    collision_radius: float = 1.02
    inter_collision: float = 0.15
    dock_position: float = 0.02
    dock_approach: float = 0.1
    dock_lateral: float = 0.02
    dock_angle_deg: float = 5.0
    max_force: float = 0.005
    max_torque: float = 0.00005
    period: float = 1.0
    substeps: int = 10
    steps: int = 120
    start_spread: tuple[float, float] = (0.2, 0.1)
    speed_range: float = 0.01
    angle_range_deg: float = 30.0
    rate_range_deg: float = 2.0
    mass: float = 1.0
    mass_range: float = 0.1
    spin_deg: float = 0.143
    spin_range_deg: float = 0.143

    def __post_init__(self) -> None:
        for name in ('side', 'collision_radius', 'inter_collision', 'dock_position',
                     'dock_approach', 'dock_lateral', 'dock_angle_deg', 'max_force',
                     'max_torque', 'period', 'mass'):
            require_positive(name, getattr(self, name))
        for name in ('speed_range', 'angle_range_deg', 'rate_range_deg', 'mass_range',
                     'spin_range_deg'):
            require_non_negative(name, getattr(self, name))
        require(math.isfinite(self.spin_deg), 'spin_deg', f'must be finite, got {self.spin_deg}')
        require(self.substeps >= 1, 'substeps', f'must be >= 1, got {self.substeps}')
        require(self.steps >= 1, 'steps', f'must be >= 1, got {self.steps}')
        require(self.mass_range < self.mass, 'mass_range', 'must be below mass')
        for value in self.start_spread:
            require_non_negative('start_spread', value)

    @property
    def dt(self) -> float:
        """Integration step, s."""
        return self.period / self.substeps

    @property
    def dock_angle(self) -> float:
        return math.radians(self.dock_angle_deg)

    @property
    def target_collision(self) -> float:
        """Closest approach of an undocked chaser centre to the target centre, m."""
        return self.collision_radius - self.dock_position


@dataclass(frozen=True)
class RewardConfig:
    """Eq. (3)-(4) weights (Table V) and the collision penalty radii (Table IX).

    :param k_position: K = k_position I2. :param k_angle: k. :param q_velocity: Q = q I2.
    :param p_action: P, on the commanded force/torque in N and N m.
    :param fuel_l1: not in the paper (0 there): weight per N s of Table XII's fuel
        ``(|f_x| + |f_y|) period`` of the step's command, so the reward charges what the fuel
        table measures; the quadratic ``a^T P a`` is nearly free at small thrust.
    :param dock_bonus: once, when an agent docks. :param incentive_1: within 1 m of its port.
    :param incentive_2: added within 0.2 m.
    :param c_target: C_target. :param c_inter: C_inter.
    :param r_h_target: hard target radius (episode ends), m. :param r_s_target: soft, m.
    :param r_h_inter: inter-agent hard radius of the penalty, m. :param r_s_inter: soft, m.
    :param r_h_episode: inter-agent distance that ends the episode, m; < 0: never (r_h,ep).
    """

    k_position: float = 1.0
    k_angle: float = 0.5
    q_velocity: float = 200.0
    p_action: float = 100.0
    fuel_l1: float = 0.0
    dock_bonus: float = 600.0
    incentive_1: float = 0.5
    incentive_2: float = 1.0
    c_target: float = 25.0
    c_inter: float = 1.0
    r_h_target: float = 0.90
    r_s_target: float = 0.98
    r_h_inter: float = 0.15
    r_s_inter: float = 0.20
    r_h_episode: float = -1.0

    def __post_init__(self) -> None:
        for name in ('k_position', 'k_angle', 'q_velocity', 'p_action', 'fuel_l1', 'dock_bonus',
                     'incentive_1', 'incentive_2', 'c_target', 'c_inter'):
            require_non_negative(name, getattr(self, name))
        require(0 < self.r_h_target < self.r_s_target, 'r_s_target',
                'must exceed r_h_target > 0')
        require(0 < self.r_h_inter < self.r_s_inter, 'r_s_inter', 'must exceed r_h_inter > 0')
        require(math.isfinite(self.r_h_episode), 'r_h_episode', 'must be finite')


@dataclass(frozen=True)
class Stage:
    """One curriculum stage (Tables VIII-IX): where it ends, its learning rate and settings."""

    number: int
    end_fraction: float
    learning_rate: float
    speed_range: float
    reward: RewardConfig = field(default_factory=RewardConfig)


def _stage(number: int, end_frames: float, lr: float, speed: float, **reward: float) -> Stage:
    return Stage(number, end_frames / 7.5e6, lr, speed, RewardConfig(**reward))


#: Tables VIII-IX; stage ends are fractions of the paper's 7.5e6 frames, so a shorter run keeps
#: the same proportions.
CURRICULUM = (
    _stage(1, 4.2e6, 3e-4, 0.01),
    _stage(2, 5.0e6, 3e-5, 0.01, r_h_episode=0.15),
    _stage(3, 6.0e6, 3e-5, 0.01, c_inter=5.0, r_h_episode=0.16),
    _stage(4, 7.5e6, 1e-5, 0.02, c_inter=5.0, r_h_episode=0.17, r_s_target=1.02),
)


def stage_at(fraction: float) -> Stage:
    """The curriculum stage in force after ``fraction`` of the training frames."""
    return next((s for s in CURRICULUM if fraction < s.end_fraction), CURRICULUM[-1])


def stage_for(frames: int, total: int, ends: tuple[int, ...] = ()) -> Stage:
    """The stage in force after ``frames`` of ``total``: at the paper's proportions, or at
    explicit cumulative stage ``ends`` (one per stage) when given."""
    if not ends:
        return stage_at(frames / total)
    return next((s for s, end in zip(CURRICULUM, ends, strict=True) if frames < end),
                CURRICULUM[-1])


def task_for(stage: Stage, task: TaskConfig | None = None) -> TaskConfig:
    """``task`` with the stage's initial-velocity range."""
    return replace(task or TaskConfig(), speed_range=stage.speed_range)
