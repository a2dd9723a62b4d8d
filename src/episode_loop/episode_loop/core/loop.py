"""The episode loop: plant, target, navigation and controller, stepped per guidance period.

Composition, every control tick (``dt`` of the plant section, 100 Hz in the papers)::

    target_sim --goal--> [guidance every period: rates] --RateIntegrator--> JointSegment
    plant (true servicer) --state--> ComputedTorqueController --efforts--> plant

The loop is built from an :class:`EpisodeSetup` alone (the sections the graph's nodes read from
the episode file), and judges with the errors of the task its monitor section names. The same
object backs the Gymnasium environments, the in-process runner and (through the nodes) the ROS
graph, so all three integrate the same equations in the same order.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from ctc_controller.core.ctc import ComputedTorqueController
from numpy.typing import NDArray
from target_sim.core.setup import goal_twist

from .episode_setup import EpisodeSetup
from .nav_state import NavState
from .pose_errors import PoseErrors
from .rates import RateIntegrator

Vector = NDArray[np.float64]


class EpisodeSim:
    """The composed plant, target and controller of one episode, stepped per guidance period."""

    def __init__(self, setup: EpisodeSetup) -> None:
        from ..tasks import get_task  # the tasks import this module

        self.setup = setup
        self.task = get_task(setup.monitor.task)
        self.controller = ComputedTorqueController(setup.controller.config)
        servicer = self.controller.servicer
        self._n_ctrl_q, self._n_ctrl_v = servicer.nq, servicer.nv
        self.plant = setup.plant.build()
        self.target = setup.target.build()
        self.base_reference = setup.controller.base_reference()
        self.segment = setup.controller.initial_segment()
        self._rates = RateIntegrator(setup.guidance.arm_q0, setup.guidance.period)
        self.last_rates = np.zeros(len(setup.guidance.arm_q0))
        self._dt = setup.plant.config.dt
        self._ticks_per_sample = setup.ticks_per_sample
        self._samples_per_step = setup.samples_per_step
        self.nav = setup.navigation.build()
        # Perfect navigation is the identity, bit for bit (the navigation tests prove it):
        # skipping it saves ~10 us a tick, and ~10 us a target sample.
        self._perfect_nav = setup.navigation.config.is_zero
        self._measured_at = -1                    # plant step count of the last measurement
        self._measured = (self.plant.q[:self._n_ctrl_q], self.plant.v[:self._n_ctrl_v])
        self._measure_target(self.goal())

    # --- state ---------------------------------------------------------------------------
    @property
    def t(self) -> float:
        return self.plant.t

    @property
    def done(self) -> bool:
        """The time limit is reached (truncation, not failure)."""
        return self.plant.t >= self.setup.monitor.duration - 1e-9

    def goal(self) -> pin.SE3:
        """Desired ee pose now, world."""
        return self.setup.target.goal(self.target)

    def setpoint(self) -> tuple[Vector, Vector]:
        """``(position, rate)`` the next guidance segment starts from (rad, rad/s)."""
        return self._rates.position, self._rates.rate

    def nav_state(self) -> NavState:
        """What navigation reports now (the true states through the measurement models)."""
        q, v = self._measure_servicer()
        target_pose, target_twist, goal = self._measured_target
        return NavState(self.t, q, v, goal, goal_twist(target_pose, target_twist, goal),
                        self.plant.failed_joints)

    # --- navigation: each true state measured once, as nav_noise measures each message -----
    def _measure_servicer(self) -> tuple[Vector, Vector]:
        if self._perfect_nav:
            q, v = self.plant.state               # read-only views, no copies
            return q[:self._n_ctrl_q], v[:self._n_ctrl_v]
        steps = round(self.plant.t / self._dt)
        if steps != self._measured_at:
            q, v = self.plant.q, self.plant.v
            arm_q, arm_v = self.plant.servicer.layout.arm_q, self.plant.servicer.layout.arm_v
            joints, rates = self.nav.measure_joints(q[arm_q], v[arm_v])
            base_pose, base_twist = self.nav.measure_base(q[:7], v[:6])
            self._measured = (np.concatenate((base_pose, joints)),
                              np.concatenate((base_twist, rates)))
            self._measured_at = steps
        return self._measured

    def _measure_target(self, goal: pin.SE3) -> None:
        """Measure the target and the ``goal`` (the pose :meth:`goal` has now)."""
        # The goal travels as a message does, (x, y, z, quaternion): the round trip is part of
        # what guidance sees, with or without noise.
        goal_xyzquat = np.concatenate((goal.translation,
                                       pin.Quaternion(goal.rotation).coeffs()))
        pose, twist = self.target.q, self.target.v
        if not self._perfect_nav:
            pose, twist = self.nav.measure_target(pose, twist)
            goal_xyzquat = self.nav.measure_goal(goal_xyzquat)
        self._measured_target = (pin.XYZQUATToSE3(pose), twist,
                                 pin.XYZQUATToSE3(goal_xyzquat))

    def errors(self) -> PoseErrors:
        """The task's errors from the true states."""
        return self._errors(self.goal())

    def _errors(self, goal: pin.SE3) -> PoseErrors:
        q = self.plant.state[0]
        rotation = pin.XYZQUATToSE3(q[:7]).rotation   # as Quaternion(q[3:7]), in one call
        servicer = self.plant.servicer
        ee = servicer.ee_placement(q)
        if servicer.layout.payload_q is None:
            return self.task.errors(rotation, ee, goal)
        # A ball-jointed payload: the task may judge the held body's attitude (paper 001).
        return self.task.errors(rotation, ee, goal,
                                payload_rotation=servicer.payload_rotation(q))

    def smallest_singular_value(self) -> float:
        """Of the true servicer's Generalized Jacobian Matrix."""
        return float(self.plant.servicer.gjm_singular_values(self.plant.state[0])[-1])

    # --- stepping --------------------------------------------------------------------------
    def step(self, rates: Vector) -> list[tuple[float, PoseErrors]]:
        """Apply desired joint ``rates`` for one guidance period; errors at each monitor sample."""
        self.segment = self._rates.segment(self.t, rates)
        self.last_rates = self._rates.rate
        series = []
        for _ in range(self._samples_per_step):
            for _ in range(self._ticks_per_sample):
                self.tick()
            self.target.step(self.setup.target.period)
            goal = self.goal()                    # once per sample, for navigation and errors
            self._measure_target(goal)
            series.append((self.t, self._errors(goal)))
        return series

    def tick(self) -> None:
        """One control period: the controller on the current state, then the plant."""
        t = self.plant.t
        q, v = self._measure_servicer()
        efforts = self.controller.compute(q, v, self.base_reference.at(t), self.segment.at(t))
        self.plant.step(efforts.joint_torque, efforts.base_wrench)
