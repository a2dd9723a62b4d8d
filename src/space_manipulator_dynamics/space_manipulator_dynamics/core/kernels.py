"""The control tick's compiled kernels (``_tick.cpp``, built with the package).

- :class:`AbaStepper` ``(model_text)``: ``step(q, v, tau, dt, q_out, v_out) -> finite``, the
  RKMK4 step of :class:`.integrator.LieGroupRK4` with ABA accelerations, the efforts held;
- :class:`ComputedTorque` ``(model_text, kp, kd, limit)``: ``compute(q, v, r*, R*, v_b*, a_b*,
  q*, qd*, qdd*, tau_out)``, the law of ``ctc_controller.core.ctc``, which configures it;
- :class:`GjmSingularValues` ``(model_text, ee_frame, arm_start, n_arm)``:
  ``singular_values(q, out)``, :meth:`.model.ServicerModel.gjm_singular_values`.

``model_text`` is ``pin.Model.saveToString()``: the kernel's model is the Python one exactly.
Arguments are C-contiguous float64 arrays of the model's sizes; anything else is a ValueError
naming the argument. Each has a Python reference its test compares it with (1e-12).
"""

from ._tick import AbaStepper, ComputedTorque, GjmSingularValues

__all__ = ['AbaStepper', 'ComputedTorque', 'GjmSingularValues']
