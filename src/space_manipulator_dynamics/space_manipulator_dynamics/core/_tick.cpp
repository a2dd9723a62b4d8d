// The control tick's kernels, compiled: one Python call each.
//
// AbaStepper: the plant's RKMK4 step, the same as
// space_manipulator_dynamics.core.integrator.LieGroupRK4.step (the reference, kept in Python)
// for accelerations a = aba(model, data, q, v, tau) with tau held over the step: four ABA and
// four integrate calls, the dexp^-1 series on the free-flyer and ball-joint blocks, the RK4 sums.
// ComputedTorque: ctc_controller's law (ctc_controller.core.ctc, which configures it and keeps
// the Python reference): the tracking error, the PD-corrected acceleration, one RNEA, the
// actuator limits. In Python the numpy calls around the Pinocchio calls cost twice the calls
// themselves (each on a 13-vector is ~0.3 us against ~10 ns of arithmetic); here they are
// loops on doubles. GjmSingularValues: ServicerModel.gjm_singular_values, the GJM's conditioning
// that the monitor and the environments read every guidance step (CRBA, the ee Jacobian, a 6 x 6
// solve, an SVD: in numpy mostly its linalg wrappers).
//
// Written against CPython's C API (no binding library: two types, one method each, buffers in
// and out) and Pinocchio's C++ headers, the same version as the pin wheel. A model arrives as
// Pinocchio's own text serialisation (Model.saveToString), so it is the Python model exactly.

#define PY_SSIZE_T_CLEAN
#include <Python.h>

#include <algorithm>
#include <array>
#include <memory>
#include <string>
#include <vector>

#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/frames.hpp>
#include <pinocchio/algorithm/joint-configuration.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/multibody.hpp>
#include <pinocchio/serialization.hpp>

#include <Eigen/SVD>

namespace {

using Vector = Eigen::VectorXd;
using MapVector = Eigen::Map<Vector>;
using ConstMapVector = Eigen::Map<const Vector>;
using ConstMapMatrix3 = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>;

// A non-commutative block of the tangent vector: [start, start + size), size 6 (se(3)) or 3.
struct Block {
  Eigen::Index start;
  int size;
};

// x + [T, x] / 2 + [T, [T, x]] / 12 on twists [v, w], [a, b] = [w_a x v_b + v_a x w_b, w_a x w_b]
void se3_dexpinv(const double * t, const double * x, double * out) {
  const double c0 = t[4] * x[2] - t[5] * x[1] + t[1] * x[5] - t[2] * x[4];
  const double c1 = t[5] * x[0] - t[3] * x[2] + t[2] * x[3] - t[0] * x[5];
  const double c2 = t[3] * x[1] - t[4] * x[0] + t[0] * x[4] - t[1] * x[3];
  const double c3 = t[4] * x[5] - t[5] * x[4];
  const double c4 = t[5] * x[3] - t[3] * x[5];
  const double c5 = t[3] * x[4] - t[4] * x[3];
  const double d0 = t[4] * c2 - t[5] * c1 + t[1] * c5 - t[2] * c4;
  const double d1 = t[5] * c0 - t[3] * c2 + t[2] * c3 - t[0] * c5;
  const double d2 = t[3] * c1 - t[4] * c0 + t[0] * c4 - t[1] * c3;
  const double d3 = t[4] * c5 - t[5] * c4;
  const double d4 = t[5] * c3 - t[3] * c5;
  const double d5 = t[3] * c4 - t[4] * c3;
  const std::array<double, 6> c{c0, c1, c2, c3, c4, c5}, d{d0, d1, d2, d3, d4, d5};
  for (int i = 0; i < 6; ++i) out[i] = x[i] + (0.5 * c[i] + d[i] / 12.0);
}

// the same for rotation vectors, [a, b] = a x b
void so3_dexpinv(const double * t, const double * x, double * out) {
  const double c0 = t[1] * x[2] - t[2] * x[1], c1 = t[2] * x[0] - t[0] * x[2],
               c2 = t[0] * x[1] - t[1] * x[0];
  const double d0 = t[1] * c2 - t[2] * c1, d1 = t[2] * c0 - t[0] * c2,
               d2 = t[0] * c1 - t[1] * c0;
  out[0] = x[0] + (0.5 * c0 + d0 / 12.0);
  out[1] = x[1] + (0.5 * c1 + d1 / 12.0);
  out[2] = x[2] + (0.5 * c2 + d2 / 12.0);
}

struct AbaKernel {
  pinocchio::Model model;
  std::unique_ptr<pinocchio::Data> data;
  std::vector<Block> blocks;
  std::array<Vector, 4> k, a;   // stage tangents (dexp^-1 of the stage velocity) and accelerations
  Vector theta, velocity, q_stage;

  explicit AbaKernel(const std::string & text) {
    model.loadFromString(text);
    data = std::make_unique<pinocchio::Data>(model);
    for (pinocchio::JointIndex j = 1; j < static_cast<pinocchio::JointIndex>(model.njoints); ++j) {
      const auto & joint = model.joints[j];
      const std::string name = joint.shortname();
      if (name == "JointModelFreeFlyer") blocks.push_back({joint.idx_v(), 6});
      else if (name == "JointModelSpherical") blocks.push_back({joint.idx_v(), 3});
      else if (joint.nq() != joint.nv())
        throw std::invalid_argument("integrator: joint type " + name + " is not supported");
    }
    for (int i = 0; i < 4; ++i) {
      k[i].resize(model.nv);
      a[i].resize(model.nv);
    }
    theta.resize(model.nv);
    velocity.resize(model.nv);
    q_stage.resize(model.nq);
  }

  // (q, v) -> (q_out, v_out) over dt, tau held: LieGroupRK4.step with a = aba(q, v, tau)
  // Returns whether the new state is finite (the plant refuses it otherwise).
  bool step(const ConstMapVector & q, const ConstMapVector & v, const ConstMapVector & tau,
            double dt, MapVector q_out, MapVector v_out) {
    k[0] = v;
    a[0] = pinocchio::aba(model, *data, q, v, tau);
    const std::array<double, 3> scale{0.5 * dt, 0.5 * dt, dt};
    for (int i = 1; i < 4; ++i) {
      theta = scale[i - 1] * k[i - 1];
      velocity = scale[i - 1] * a[i - 1];
      velocity += v;
      pinocchio::integrate(model, q, theta, q_stage);
      a[i] = pinocchio::aba(model, *data, q_stage, velocity, tau);
      k[i] = velocity;
      for (const Block & block : blocks) {
        const double * t = theta.data() + block.start;
        const double * x = velocity.data() + block.start;
        double * out = k[i].data() + block.start;
        if (block.size == 6) se3_dexpinv(t, x, out);
        else so3_dexpinv(t, x, out);
      }
    }
    const double w1 = (1.0 / 6.0) * dt, w2 = (2.0 / 6.0) * dt;   // as numpy: weights * dt
    theta = w1 * k[0] + w2 * k[1] + w2 * k[2] + w1 * k[3];
    v_out = v + (w1 * a[0] + w2 * a[1] + w2 * a[2] + w1 * a[3]);
    pinocchio::integrate(model, q, theta, q_out);
    return q_out.allFinite() && v_out.allFinite();
  }
};

// tau = clip(rnea(q, v, a*_d + K_d (v* - v) + K_p e)), e = [R_b^T (r* - r), log3(R_b^T R*),
// q* - q_arm]: ComputedTorqueController.compute, in its order of operations.
struct CtcKernel {
  pinocchio::Model model;
  std::unique_ptr<pinocchio::Data> data;
  Vector kp, kd, limit, error, a_cmd;

  // The gains and limits (nv each) are set after, from the caller's buffers.
  explicit CtcKernel(const std::string & text) {
    model.loadFromString(text);
    if (model.nv < 6 || model.nq != model.nv + 1 ||
        model.joints[1].shortname() != "JointModelFreeFlyer")
      throw std::invalid_argument("ctc: expected a free-flyer base and revolute joints");
    data = std::make_unique<pinocchio::Data>(model);
    error.resize(model.nv);
    a_cmd.resize(model.nv);
  }

  void compute(const ConstMapVector & q, const ConstMapVector & v, const ConstMapVector & r_ref,
               const ConstMapMatrix3 & rotation_ref, const ConstMapVector & twist_ref,
               const ConstMapVector & twist_rate_ref, const ConstMapVector & q_ref,
               const ConstMapVector & rate_ref, const ConstMapVector & acceleration_ref,
               MapVector tau) {
    const Eigen::Index n = model.nv - 6;
    const Eigen::Quaterniond quaternion(q[6], q[3], q[4], q[5]);
    const Eigen::Matrix3d rotation_t = quaternion.toRotationMatrix().transpose();
    error.head<3>() = rotation_t * (r_ref - q.head<3>());
    error.segment<3>(3) = pinocchio::log3(Eigen::Matrix3d(rotation_t * rotation_ref));
    error.tail(n) = q_ref - q.tail(n);
    a_cmd.head<6>() = twist_ref;
    a_cmd.tail(n) = rate_ref;
    a_cmd -= v;
    a_cmd = a_cmd.cwiseProduct(kd);
    a_cmd.head<6>() += twist_rate_ref;
    a_cmd.tail(n) += acceleration_ref;
    a_cmd += error.cwiseProduct(kp);
    tau = pinocchio::rnea(model, *data, q, v, a_cmd);
    tau = tau.cwiseMin(limit).cwiseMax(-limit);
  }
};


// The singular values, descending, of the GJM J_m - J_b H_b^-1 H_bm (ee Jacobian in world
// axes; H from CRBA's upper triangle): ServicerModel.gjm_singular_values.
struct GjmKernel {
  pinocchio::Model model;
  std::unique_ptr<pinocchio::Data> data;
  pinocchio::FrameIndex frame = 0;
  Eigen::Index arm_start = 0, n_arm = 0;
  Eigen::Matrix<double, 6, Eigen::Dynamic> jacobian;

  explicit GjmKernel(const std::string & text) {
    model.loadFromString(text);
    data = std::make_unique<pinocchio::Data>(model);
    jacobian.setZero(6, model.nv);
  }

  void singular_values(const ConstMapVector & q, MapVector out) {
    jacobian.setZero();
    pinocchio::computeFrameJacobian(model, *data, q, frame, pinocchio::LOCAL_WORLD_ALIGNED,
                                    jacobian);
    pinocchio::crba(model, *data, q);
    const Eigen::Matrix<double, 6, 6> base = data->M.topLeftCorner<6, 6>()
                                                 .selfadjointView<Eigen::Upper>();
    const Eigen::MatrixXd coupling =
        base.partialPivLu().solve(data->M.block(0, arm_start, 6, n_arm));
    const Eigen::MatrixXd gjm =
        jacobian.middleCols(arm_start, n_arm) - jacobian.leftCols<6>() * coupling;
    out = Eigen::JacobiSVD<Eigen::MatrixXd>(gjm).singularValues();
  }
};

// The buffers of one call, each argument a C-contiguous float64 buffer of its size; released
// when the call returns.
class Buffers {
 public:
  Buffers() = default;
  Buffers(const Buffers &) = delete;
  Buffers & operator=(const Buffers &) = delete;
  ~Buffers() {
    for (int i = 0; i < held_; ++i) PyBuffer_Release(&views_[i]);
  }

  // false, with a Python error naming `name`, when `object` is not `size` float64 values
  bool add(PyObject * object, Eigen::Index size, const char * name, bool writable = false) {
    Py_buffer * view = &views_[held_];
    const int flags = PyBUF_C_CONTIGUOUS | PyBUF_FORMAT | (writable ? PyBUF_WRITABLE : 0);
    if (PyObject_GetBuffer(object, view, flags) != 0) {   // e.g. not contiguous, read-only
      PyObject *type, *value, *traceback;
      PyErr_Fetch(&type, &value, &traceback);
      PyObject * reason = value != nullptr ? PyObject_Str(value) : nullptr;
      PyErr_Format(PyExc_ValueError, "%s: expected %zd contiguous float64 values (%S)", name,
                   static_cast<Py_ssize_t>(size), reason != nullptr ? reason : Py_None);
      Py_XDECREF(reason);
      Py_XDECREF(type);
      Py_XDECREF(value);
      Py_XDECREF(traceback);
      return false;
    }
    ++held_;
    const bool doubles = view->format != nullptr && std::string(view->format) == "d";
    if (!doubles || view->len / view->itemsize != size) {
      PyErr_Format(PyExc_ValueError, "%s: expected %zd contiguous float64 values, got format "
                   "%s with %zd elements", name, static_cast<Py_ssize_t>(size),
                   view->format ? view->format : "?", view->len / view->itemsize);
      return false;
    }
    return true;
  }

  ConstMapVector in(int i) const {
    return ConstMapVector(static_cast<const double *>(views_[i].buf),
                          views_[i].len / views_[i].itemsize);
  }
  MapVector out(int i) {
    return MapVector(static_cast<double *>(views_[i].buf), views_[i].len / views_[i].itemsize);
  }
  ConstMapMatrix3 matrix3(int i) const {
    return ConstMapMatrix3(static_cast<const double *>(views_[i].buf));
  }

 private:
  std::array<Py_buffer, 10> views_{};
  int held_ = 0;
};

// A kernel on the model serialised in `text` (a str), or nullptr with a Python error.
template <typename K>
K * build(PyObject * text, const char * what) {
  Py_ssize_t length = 0;
  const char * chars = PyUnicode_AsUTF8AndSize(text, &length);
  if (chars == nullptr) return nullptr;
  try {
    return new K(std::string(chars, static_cast<size_t>(length)));
  } catch (const std::exception & error) {
    PyErr_Format(PyExc_ValueError, "%s: cannot build the compiled kernel: %s", what,
                 error.what());
    return nullptr;
  }
}

template <typename K>
struct KernelObject {
  PyObject_HEAD
  K * kernel;
};

template <typename K>
void kernel_dealloc(KernelObject<K> * self) {
  delete self->kernel;
  Py_TYPE(self)->tp_free(reinterpret_cast<PyObject *>(self));
}

using StepperObject = KernelObject<AbaKernel>;
using CtcObject = KernelObject<CtcKernel>;

int stepper_init(StepperObject * self, PyObject * args, PyObject *) {
  PyObject * text;
  if (!PyArg_ParseTuple(args, "U", &text)) return -1;
  delete self->kernel;
  self->kernel = build<AbaKernel>(text, "integrator");
  return self->kernel != nullptr ? 0 : -1;
}

PyObject * stepper_step(StepperObject * self, PyObject * const * args, Py_ssize_t nargs) {
  if (self->kernel == nullptr || nargs != 6) {
    PyErr_SetString(PyExc_TypeError, "step(q, v, tau, dt, q_out, v_out) of an initialised "
                    "AbaStepper");
    return nullptr;
  }
  const double dt = PyFloat_AsDouble(args[3]);
  if (dt == -1.0 && PyErr_Occurred()) return nullptr;
  AbaKernel & kernel = *self->kernel;
  const Eigen::Index nq = kernel.model.nq, nv = kernel.model.nv;
  Buffers b;
  if (!b.add(args[0], nq, "q") || !b.add(args[1], nv, "v") || !b.add(args[2], nv, "tau") ||
      !b.add(args[4], nq, "q_out", true) || !b.add(args[5], nv, "v_out", true))
    return nullptr;
  return PyBool_FromLong(kernel.step(b.in(0), b.in(1), b.in(2), dt, b.out(3), b.out(4)));
}

int ctc_init(CtcObject * self, PyObject * args, PyObject *) {
  PyObject *text, *kp, *kd, *limit;
  if (!PyArg_ParseTuple(args, "UOOO", &text, &kp, &kd, &limit)) return -1;
  delete self->kernel;
  self->kernel = build<CtcKernel>(text, "ctc");
  if (self->kernel == nullptr) return -1;
  CtcKernel & kernel = *self->kernel;
  const Eigen::Index nv = kernel.model.nv;
  Buffers b;
  if (!b.add(kp, nv, "kp") || !b.add(kd, nv, "kd") || !b.add(limit, nv, "limit")) return -1;
  kernel.kp = b.in(0);
  kernel.kd = b.in(1);
  kernel.limit = b.in(2);
  return 0;
}

PyObject * ctc_compute(CtcObject * self, PyObject * const * args, Py_ssize_t nargs) {
  if (self->kernel == nullptr || nargs != 10) {
    PyErr_SetString(PyExc_TypeError, "compute(q, v, r_ref, rotation_ref, twist_ref, "
                    "twist_rate_ref, q_ref, rate_ref, acceleration_ref, tau_out) of an "
                    "initialised ComputedTorque");
    return nullptr;
  }
  CtcKernel & kernel = *self->kernel;
  const Eigen::Index nq = kernel.model.nq, nv = kernel.model.nv, n = nv - 6;
  Buffers b;
  if (!b.add(args[0], nq, "q") || !b.add(args[1], nv, "v") || !b.add(args[2], 3, "r_ref") ||
      !b.add(args[3], 9, "rotation_ref") || !b.add(args[4], 6, "twist_ref") ||
      !b.add(args[5], 6, "twist_rate_ref") || !b.add(args[6], n, "q_ref") ||
      !b.add(args[7], n, "rate_ref") || !b.add(args[8], n, "acceleration_ref") ||
      !b.add(args[9], nv, "tau_out", true))
    return nullptr;
  kernel.compute(b.in(0), b.in(1), b.in(2), b.matrix3(3), b.in(4), b.in(5), b.in(6), b.in(7),
                 b.in(8), b.out(9));
  Py_RETURN_NONE;
}

using GjmObject = KernelObject<GjmKernel>;

int gjm_init(GjmObject * self, PyObject * args, PyObject *) {
  PyObject * text;
  Py_ssize_t frame, arm_start, n_arm;
  if (!PyArg_ParseTuple(args, "Unnn", &text, &frame, &arm_start, &n_arm)) return -1;
  delete self->kernel;
  self->kernel = build<GjmKernel>(text, "gjm");
  if (self->kernel == nullptr) return -1;
  GjmKernel & kernel = *self->kernel;
  if (frame < 0 || frame >= static_cast<Py_ssize_t>(kernel.model.nframes) || arm_start < 6 ||
      n_arm < 1 || arm_start + n_arm > kernel.model.nv) {
    PyErr_Format(PyExc_ValueError, "gjm: frame %zd, arm [%zd, %zd) do not fit the model "
                 "(%d frames, nv %d)", frame, arm_start, arm_start + n_arm,
                 kernel.model.nframes, kernel.model.nv);
    delete self->kernel;
    self->kernel = nullptr;
    return -1;
  }
  kernel.frame = static_cast<pinocchio::FrameIndex>(frame);
  kernel.arm_start = arm_start;
  kernel.n_arm = n_arm;
  return 0;
}

PyObject * gjm_singular_values(GjmObject * self, PyObject * const * args, Py_ssize_t nargs) {
  if (self->kernel == nullptr || nargs != 2) {
    PyErr_SetString(PyExc_TypeError, "singular_values(q, out) of an initialised "
                    "GjmSingularValues");
    return nullptr;
  }
  GjmKernel & kernel = *self->kernel;
  Buffers b;
  if (!b.add(args[0], kernel.model.nq, "q") ||
      !b.add(args[1], std::min<Eigen::Index>(6, kernel.n_arm), "out", true))
    return nullptr;
  kernel.singular_values(b.in(0), b.out(1));
  Py_RETURN_NONE;
}

// A METH_FASTCALL method entry; the sentinel that ends a table.
template <typename F>
PyMethodDef fastcall(const char * name, F function, const char * doc) {
  return {name, reinterpret_cast<PyCFunction>(reinterpret_cast<void (*)()>(function)),
          METH_FASTCALL, doc};
}
constexpr PyMethodDef END = {nullptr, nullptr, 0, nullptr};

PyMethodDef stepper_methods[] = {
    fastcall("step", stepper_step,
             "step(q, v, tau, dt, q_out, v_out) -> finite: one RKMK4 step with ABA "
             "accelerations, into the out buffers; whether the new state is finite"),
    END};
PyMethodDef ctc_methods[] = {
    fastcall("compute", ctc_compute,
             "compute(q, v, r_ref, rotation_ref, twist_ref, twist_rate_ref, q_ref, rate_ref, "
             "acceleration_ref, tau_out): the clipped computed torque, into tau_out"),
    END};
PyMethodDef gjm_methods[] = {
    fastcall("singular_values", gjm_singular_values,
             "singular_values(q, out): the GJM's min(6, n_arm) singular values, descending, "
             "into out"),
    END};

PyTypeObject StepperType = {PyVarObject_HEAD_INIT(nullptr, 0)};
PyTypeObject CtcType = {PyVarObject_HEAD_INIT(nullptr, 0)};
PyTypeObject GjmType = {PyVarObject_HEAD_INIT(nullptr, 0)};

PyModuleDef module_def = {PyModuleDef_HEAD_INIT, "_tick",
                          "The control tick's compiled kernels (see integrator.py, "
                          "ctc_controller.core.ctc).", -1, nullptr};

template <typename K>
bool ready(PyTypeObject & type, const char * name, const char * doc, initproc init,
           PyMethodDef * methods) {
  type.tp_name = name;
  type.tp_basicsize = sizeof(KernelObject<K>);
  type.tp_flags = Py_TPFLAGS_DEFAULT;
  type.tp_doc = doc;
  type.tp_new = PyType_GenericNew;
  type.tp_init = init;
  type.tp_dealloc = reinterpret_cast<destructor>(kernel_dealloc<K>);
  type.tp_methods = methods;
  return PyType_Ready(&type) == 0;
}

}  // namespace

PyMODINIT_FUNC PyInit__tick() {
  if (!ready<AbaKernel>(StepperType, "space_manipulator_dynamics.core._tick.AbaStepper",
                     "AbaStepper(model_text): RKMK4 steps of the model serialised in "
                     "model_text (pinocchio Model.saveToString())",
                     reinterpret_cast<initproc>(stepper_init), stepper_methods) ||
      !ready<CtcKernel>(CtcType, "space_manipulator_dynamics.core._tick.ComputedTorque",
                        "ComputedTorque(model_text, kp, kd, limit): the computed-torque law "
                        "on the model serialised in model_text, gains and limits (nv,)",
                        reinterpret_cast<initproc>(ctc_init), ctc_methods) ||
      !ready<GjmKernel>(GjmType, "space_manipulator_dynamics.core._tick.GjmSingularValues",
                        "GjmSingularValues(model_text, ee_frame, arm_start, n_arm): the GJM's "
                        "singular values of the model serialised in model_text",
                        reinterpret_cast<initproc>(gjm_init), gjm_methods))
    return nullptr;
  PyObject * module = PyModule_Create(&module_def);
  if (module == nullptr) return nullptr;
  for (auto [name, type] : {std::pair{"AbaStepper", &StepperType},
                            std::pair{"ComputedTorque", &CtcType},
                            std::pair{"GjmSingularValues", &GjmType}}) {
    Py_INCREF(type);
    if (PyModule_AddObject(module, name, reinterpret_cast<PyObject *>(type)) < 0) {
      Py_DECREF(type);
      Py_DECREF(module);
      return nullptr;
    }
  }
  return module;
}
