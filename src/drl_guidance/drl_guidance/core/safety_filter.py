"""A control-barrier-function safety filter on any guidance law's joint-rate command.

For every monitored pair k the barrier is ``h_k = d_k - margin`` (coal's signed distance, see
:mod:`.pair_rates` for ``g_k`` and ``drift_k``). The filter returns the rates closest to the
command ``u_ref`` that keep every barrier's decay no faster than ``gamma h_k`` (Ames et al.,
"Control barrier functions: theory and applications", ECC 2019, eq. (8))::

    min_{u, s}  1/2 |u - u_ref|^2 + rho s
    s.t.        g_k (u_prev + u) / 2 + s >= -gamma h_k - drift_k   (pairs with d_k < activation)
                g_k u + s                >= -gamma h_k - drift_k
                -u_max <= u <= u_max,  s >= 0

The rates enter as the episode loop applies them (:mod:`episode_loop.core.rates`): a command
is *reached* at the end of its period by a ramp from the previous one, so the joints move over
the period by ``T (u_prev + u) / 2``, and that mean rate is what must keep the barrier (a
constraint on ``u`` alone let the old rate carry the arm into contact during the ramp).
``u_prev`` is the filter's own previous output; with ``gamma T < 1`` the discrete barrier
``h_{k+1} >= (1 - gamma T) h_k`` holds to first order. The second row keeps the rate the ramp
ends at safe to hold: with the first alone the filter chattered (a retreat at the limit let the
next command dive in, since only the mean counted) until the bounds could not pull out.

The slack ``s`` (an exact penalty: linear, so it stays 0 whenever the barrier can be kept)
keeps the problem feasible when the joint-rate bounds cannot outrun the moving
target (a drifting body closing faster than the arm can retreat): the filter then does the
least-violating thing and reports it (``FilterStats.infeasible``). Pairs farther than
``activation`` get no row bound (their ``l`` is -inf), so the QP keeps one fixed size.

Solver: proxsuite's dense ProxQP (Bambade et al., RSS 2022), warm-started from the last
solution; a problem of 4 or 8 variables and 10-60 rows is what its dense backend is built for
(OSQP's sparse ADMM would need more iterations to the same accuracy; benchmark:
``benchmarks/safety_filter.py``).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import proxsuite
from episode_loop.core.nav_state import NavState
from numpy.typing import NDArray
from spacegnc_util.core.validation import require, require_non_negative, require_positive

from .pair_rates import ClearanceGeometry

Vector = NDArray[np.float64]


@dataclass(frozen=True)
class SafetyFilterConfig:
    """:param margin: m, the clearance every pair keeps (capture: 1 cm; the 3 cm first chosen
        stopped the arm on paths that clear the body by 1.4-2.8 cm, 10 of 116 reachable tuning
        draws of paper 003's cooperative case, seeds no campaign uses).
    :param gamma: 1/s, the barrier's allowed decay rate (below 1 / guidance period, so one
        held command cannot cross the margin in one step at the linearised rate).
    :param activation: m, pairs closer than this get a constraint row.
    :param slack_weight: rho, rad/s per m/s: the price of violating the barrier (a last
        resort; larger than any useful Lagrange multiplier, so the penalty is exact).
    :param rate_limit: rad/s, every joint's bound.
    """

    margin: float = 0.01
    gamma: float = 1.5
    activation: float = 0.4
    slack_weight: float = 1e3
    rate_limit: float = 0.5

    def __post_init__(self) -> None:
        require_non_negative('safety_filter.margin', self.margin)
        for name in ('gamma', 'activation', 'slack_weight', 'rate_limit'):
            require_positive(f'safety_filter.{name}', getattr(self, name))
        require(self.activation > self.margin, 'safety_filter.activation',
                f'must exceed the margin ({self.margin} m)')


@dataclass
class FilterStats:
    """How often and by how much the filter changed the command.

    :param steps: commands filtered.  :param changed: commands it changed (by > 1e-6 rad/s).
    :param infeasible: commands where the slack was used (the barrier could not be kept).
    :param total_change: sum over steps of max_j |u_j - u_ref_j|, rad/s.
    :param max_change: the largest such change, rad/s.
    """

    steps: int = 0
    changed: int = 0
    infeasible: int = 0
    total_change: float = 0.0
    max_change: float = 0.0

    def record(self, change: float, slack: float) -> None:
        self.steps += 1
        self.changed += int(change > 1e-6)
        self.infeasible += int(slack > 1e-6)
        self.total_change += change
        self.max_change = max(self.max_change, change)

    def __str__(self) -> str:
        return (f'changed {self.changed}/{self.steps} commands (at most '
                f'{self.max_change:.3g} rad/s), barrier kept by slack {self.infeasible} times')


@dataclass
class SafetyFilter:
    """The CBF-QP above, one per episode (it warm-starts from its last solution)."""

    geometry: ClearanceGeometry
    config: SafetyFilterConfig = field(default_factory=SafetyFilterConfig)
    stats: FilterStats = field(default_factory=FilterStats)

    def __post_init__(self) -> None:
        n_pairs = len(self.geometry.scene.pairs)
        n_arm = self.geometry.model.nv - 6
        self._n = n_arm + 1                                  # rates, slack
        self._qp = proxsuite.proxqp.dense.QP(self._n, 0, 2 * n_pairs, True)
        self._qp.settings.eps_abs = 1e-9
        self._qp.settings.initial_guess = (
            proxsuite.proxqp.InitialGuess.WARM_START_WITH_PREVIOUS_RESULT)
        hessian = np.eye(self._n)
        hessian[-1, -1] = 1e-9                               # the slack's price is linear
        self._hessian = hessian
        limit = self.config.rate_limit
        self._l_box = np.concatenate((-limit * np.ones(n_arm), [0.0]))
        self._u_box = np.concatenate((limit * np.ones(n_arm), [1e3]))
        self._upper = np.full(2 * n_pairs, 1e20)
        self._previous = np.zeros(n_arm)                    # the arm starts at rest
        self._initialised = False

    def __call__(self, nav: NavState, command: Vector) -> Vector:
        """The filtered joint rates (one per arm joint) for ``command`` at ``nav``."""
        cfg = self.config
        state = self.geometry.at(nav)
        distance = state.distances.distance
        ones = np.ones((distance.size, 1))
        constraint = np.vstack((np.hstack((0.5 * state.gradient, ones)),
                                np.hstack((state.gradient, ones))))
        barrier = -cfg.gamma * (distance - cfg.margin) - state.drift
        barrier[distance >= cfg.activation] = -1e20
        lower = np.concatenate((barrier - 0.5 * state.gradient @ self._previous, barrier))
        reference = np.clip(command, -cfg.rate_limit, cfg.rate_limit)
        linear = np.concatenate((-reference, [cfg.slack_weight]))
        if not self._initialised:
            self._qp.init(self._hessian, linear, None, None, constraint, lower, self._upper,
                          self._l_box, self._u_box)
            self._initialised = True
        else:
            self._qp.update(g=linear, C=constraint, l=lower, u=self._upper)
        self._qp.solve()
        solution = self._qp.results.x
        rates = np.clip(solution[:-1], -cfg.rate_limit, cfg.rate_limit)
        self._previous = rates
        self.stats.record(float(np.abs(rates - np.asarray(command)).max()), float(solution[-1]))
        return rates


class FilteredGuidance:
    """``filter(nav, law(nav))``: the safety filter behind any guidance law."""

    def __init__(self, law, safety_filter: SafetyFilter) -> None:
        self.law = law
        self.filter = safety_filter

    @property
    def servicer(self):
        """The law's servicer model (the guidance node names its joints)."""
        return self.law.servicer

    @property
    def uses_health(self) -> bool:
        """Whether the law reads the joints' health."""
        return getattr(self.law, 'uses_health', False)

    def __call__(self, nav: NavState) -> Vector:
        return self.filter(nav, self.law(nav))
