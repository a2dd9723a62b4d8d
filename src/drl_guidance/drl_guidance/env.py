"""Gymnasium environment of the motion-synchronisation episode (papers 000-002).

An adapter around the episode loop (:class:`~episode_loop.core.loop.EpisodeSim`) with the
motion-synchronisation task: one ``step`` is one
0.3 s guidance period. ``import drl_guidance.env`` registers it as ``MotionSync-v0``::

    import gymnasium as gym
    import drl_guidance.env  # noqa: F401  (registers MotionSync-v0)

    env = gym.make('MotionSync-v0', duration=420.0)
    obs, info = env.reset(seed=0)
    obs, reward, terminated, truncated, info = env.step(env.action_space.sample())

- action: (n,) float32 in [-1, 1], one per arm joint of the scenario's servicer: the desired
  joint rates over ``max_joint_rate`` (rad/s); with the episode's ``setpoint_leak`` (paper 001)
  they pass through its set-point anti-windup (:mod:`.core.setpoint_leak`) as a served policy's do.
- observation: (33,) float32, :func:`~drl_guidance.core.observation.build_observation`.
- reward: :func:`~drl_guidance.core.reward.apf_reward` of the potential at the step's last
  error sample (10 Hz) against the previous step's; the terms are in ``info['reward_terms']``.
- terminated: the Generalized Jacobian Matrix's smallest singular value is below the scenario's
  ``min_singular_value`` (failure). Success does not end an episode (paper 001: an episode runs
  to the end; success is judged afterwards on the error series).
- truncated: the time limit (``scenario.duration``); bootstrap on it.
- ``failure`` (:class:`~drl_guidance.core.failure.FailureDraw`, paper 002): drawn episodes get
  a locked joint with its chance, and with ``failure.observe`` the observation is (40,), the
  failed-joint one-hot appended (the plant's health, never the controller's knowledge).
- ``reset(options={'scenario': MotionSyncScenario})`` pins an episode (campaigns), used as is
  (its own duration included); ``options={'randomisation': Randomisation}`` changes the ranges
  drawn from, for this and the following resets.
"""

from __future__ import annotations

from dataclasses import replace
from typing import Any

import gymnasium as gym
import numpy as np
from episode_loop.core.loop import EpisodeSim
from episode_loop.core.nav_state import NavState
from episode_loop.core.pose_errors import PoseErrors
from episode_loop.core.task import Task
from episode_loop.tasks import post_grasp
from episode_loop.tasks.motion_sync import TASK, MotionSyncScenario, Randomisation
from numpy.typing import NDArray
from space_manipulator_dynamics.core.model import ServicerModel

from .core.failure import FailureDraw
from .core.observation import MAX_JOINT_RATE, build_observation, observation_size
from .core.reward import apf_potential, apf_reward
from .core.setpoint_leak import SetpointLeak

ENV_ID = 'MotionSync-v0'
#: Paper 001's post-grasp reconfiguration on the same adapter (:class:`PostGraspEnv`).
POST_GRASP_ENV_ID = 'PostGrasp-v0'


class MotionSyncEnv(gym.Env):
    """Learned guidance of the servicer arm; see the module docstring.

    :param randomisation: ranges of the per-episode draw (paper 000's by default).
    :param duration: episode length of drawn scenarios, s (paper 000: 420).
    :param max_joint_rate: rad/s, the joint rate an action of 1 asks for.
    :param base_scenario: the scenario drawn around (duration replaced by ``duration``).
    :param failure: joint failures drawn per episode (None: none, paper 000).
    """

    metadata = {'render_modes': []}
    #: The task whose episodes this environment steps (its scenario and randomisation types).
    task: Task = TASK

    def __init__(self, randomisation: Randomisation | None = None, duration: float = 420.0,
                 max_joint_rate: float = MAX_JOINT_RATE,
                 base_scenario: MotionSyncScenario | None = None,
                 failure: FailureDraw | None = None) -> None:
        if not max_joint_rate > 0.0:
            raise ValueError(f'max_joint_rate must be > 0, got {max_joint_rate!r}')
        self.randomisation = randomisation or self.task.randomisation_type()
        self.duration = float(duration)
        self.max_joint_rate = float(max_joint_rate)
        self.failure = failure
        self.failure_context = failure is not None and failure.observe
        self.base_scenario = replace(base_scenario or self.task.scenario_type(),
                                     duration=self.duration)
        n_joints = len(ServicerModel(self.base_scenario.ctc.model).joint_names)
        self.action_space = gym.spaces.Box(-1.0, 1.0, (n_joints,), dtype=np.float32)
        self.observation_space = gym.spaces.Box(
            -np.inf, np.inf, (observation_size(self.failure_context),), dtype=np.float32)
        self.sim: EpisodeSim | None = None
        self.scenario: MotionSyncScenario | None = None
        self.servicer: ServicerModel | None = None
        self._potential = 0.0
        self._leak: SetpointLeak | None = None
        self._nav: NavState | None = None

    def reset(self, *, seed: int | None = None,
              options: dict[str, Any] | None = None) -> tuple[NDArray[np.float32], dict]:
        super().reset(seed=seed)
        options = options or {}
        if 'randomisation' in options:
            self.randomisation = options['randomisation']
        scenario = options.get('scenario')
        if scenario is None:
            scenario = self.task.sample(self.np_random, self.randomisation, self.base_scenario)
            scenario = replace(scenario, nav_seed=int(self.np_random.integers(2 ** 31)))
            if self.failure is not None:
                scenario = replace(scenario, locks=self.failure.draw(self.np_random))
        elif not isinstance(scenario, self.task.scenario_type):
            raise TypeError(f"options['scenario'] must be a {self.task.scenario_type.__name__}, "
                            f'got {type(scenario).__name__}')
        self.scenario = scenario
        self.sim = EpisodeSim(self.task.setup(scenario))
        model = self.sim.setup.guidance.model
        if self.servicer is None or self.servicer.config != model:
            self.servicer = ServicerModel(model)
        errors = self.sim.errors()
        self._potential = apf_potential(errors)
        self._leak = SetpointLeak.of(self.sim.setup.guidance)
        return self._observation(), self._info(errors,
                                               self.sim.setup.monitor.thresholds.inside(errors))

    def step(self, action: NDArray[np.float32]
             ) -> tuple[NDArray[np.float32], float, bool, bool, dict]:
        if self.sim is None:
            raise RuntimeError('step() before reset()')
        action = np.asarray(action, dtype=float).reshape(-1).clip(-1.0, 1.0)
        rates = action * self.max_joint_rate
        if self._leak is not None:        # as the guidance serves the policy (PolicyGuidance)
            rates = self._leak.apply(rates, self._nav.joints, self.max_joint_rate)
        _, errors = self.sim.step(rates)[-1]   # the last 10 Hz sample
        potential = apf_potential(errors)
        inside = self.sim.setup.monitor.thresholds.inside(errors)
        terms = apf_reward(self._potential, potential, inside)
        self._potential = potential
        info = self._info(errors, inside)
        info['reward_terms'] = terms
        terminated = info['min_singular_value'] < self.sim.setup.monitor.min_singular_value
        return (self._observation(), float(sum(terms.values())), bool(terminated),
                bool(self.sim.done), info)

    def _observation(self) -> NDArray[np.float32]:
        self._nav = self.sim.nav_state()      # also what the next step's anti-windup reads
        return build_observation(self._nav, self.servicer, self.sim.last_rates,
                                 max_joint_rate=self.max_joint_rate,
                                 failure_context=self.failure_context)

    def _info(self, errors: PoseErrors, inside: bool) -> dict[str, Any]:
        return {
            't': self.sim.t,
            'errors': errors,
            'inside': inside,
            'min_singular_value': self.sim.smallest_singular_value(),
        }


class PostGraspEnv(MotionSyncEnv):
    """Paper 001's post-grasp reconfiguration: the same observation (eq. (7)), action (eq.
    (8)), reward (eqs. (9)-(11)) and singular-GJM termination, on the post_grasp task (the
    errors are the target's; the controller's and the observation's model carry no target)."""

    task: Task = post_grasp.TASK


if ENV_ID not in gym.registry:
    gym.register(id=ENV_ID, entry_point='drl_guidance.env:MotionSyncEnv')
if POST_GRASP_ENV_ID not in gym.registry:
    gym.register(id=POST_GRASP_ENV_ID, entry_point='drl_guidance.env:PostGraspEnv')
