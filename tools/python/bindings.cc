// The Python module's conversions between numpy and Eigen, and tracked motions as dicts.
#include "tools/python/bindings.h"

#include <cmath>
#include <cstdio>
#include <string>

#include "core/trajectory.h"

namespace stylecost::bindings {

// ---------------------------------------------------------------------------------------------
// numpy <-> Eigen

// A [rows, cols] float64 array (any float dtype is cast); ValueError naming `what` otherwise.
Eigen::MatrixXd Matrix(const py::handle& obj, const char* what, int rows, int cols,
                       const char* shape) {
  Array a;
  try {
    a = Array::ensure(obj);
  } catch (...) {
  }
  if (!a) throw py::value_error(std::string(what) + ": expected a float array of shape " + shape);
  if (a.ndim() != 2 || (rows >= 0 && a.shape(0) != rows) || (cols >= 0 && a.shape(1) != cols)) {
    std::string got = "(";
    for (py::ssize_t i = 0; i < a.ndim(); ++i) got += (i ? ", " : "") + std::to_string(a.shape(i));
    throw py::value_error(std::string(what) + ": expected shape " + shape + ", got " + got +
                          (a.ndim() == 1 ? ",)" : ")"));
  }
  // Row-major [r, c] is column-major [c, r]: transpose into D x T.
  Eigen::MatrixXd m =
      Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
          a.data(), a.shape(0), a.shape(1));
  for (Eigen::Index i = 0; i < m.size(); ++i)
    if (!std::isfinite(m.data()[i]))
      throw py::value_error(std::string(what) + ": expected finite values, found " +
                            std::to_string(m.data()[i]));
  return m;
}

// Waypoints [T, D] as the D x T matrix C++ plans with.
Eigen::MatrixXd Waypoints(const py::handle& obj, int D, const char* what) {
  const std::string shape = "(T, " + std::to_string(D) + ")";
  Eigen::MatrixXd rows = Matrix(obj, what, -1, D, shape.c_str());
  if (rows.rows() < 3)
    throw py::value_error(std::string(what) + ": expected at least 3 waypoints, got " +
                          std::to_string(rows.rows()));
  return rows.transpose();
}

Eigen::VectorXd Vector(const py::handle& obj, const char* what, int n) {
  Array a;
  try {
    a = Array::ensure(obj);
  } catch (...) {
  }
  if (!a || a.ndim() != 1 || (n >= 0 && a.shape(0) != n))
    throw py::value_error(std::string(what) + ": expected a float array of shape (" +
                          (n >= 0 ? std::to_string(n) : std::string("N")) + ",)");
  Eigen::VectorXd v = Eigen::Map<const Eigen::VectorXd>(a.data(), a.shape(0));
  for (double x : v)
    if (!std::isfinite(x)) throw py::value_error(std::string(what) + ": expected finite values");
  return v;
}

// A column-major matrix (rows x cols) as ndarray[cols, rows] (its transpose, C order).
py::array_t<double> Transposed(const Eigen::MatrixXd& m) {
  py::array_t<double> a({m.cols(), m.rows()});
  Eigen::Map<Eigen::MatrixXd>(a.mutable_data(), m.rows(), m.cols()) = m;
  return a;
}

py::array_t<double> ToArray(const Eigen::VectorXd& v) {
  py::array_t<double> a(v.size());
  std::copy(v.data(), v.data() + v.size(), a.mutable_data());
  return a;
}

py::object JsonToPy(const nlohmann::json& j) {
  return py::module_::import("json").attr("loads")(j.dump());
}

// ---------------------------------------------------------------------------------------------
// Tracked motions

py::dict TrackedDict(const TrackedMotion& m) {
  const int N = m.num_steps(), T = static_cast<int>(m.waypoint_time.size());
  py::array_t<double> pos({N, 3}), quat({N, 4}), vel({N, 3}), dir({N, 3}), wpos({T, 3});
  auto P = pos.mutable_unchecked<2>();
  auto Q = quat.mutable_unchecked<2>();
  auto V = vel.mutable_unchecked<2>();
  auto R = dir.mutable_unchecked<2>();
  for (int k = 0; k < N; ++k) {
    const EeState& e = m.ee[k];
    for (int i = 0; i < 3; ++i) {
      P(k, i) = e.position[i];
      V(k, i) = e.velocity[i];
      R(k, i) = e.direction[i];
    }
    Q(k, 0) = e.orientation.w();
    Q(k, 1) = e.orientation.x();
    Q(k, 2) = e.orientation.y();
    Q(k, 3) = e.orientation.z();
  }
  auto W = wpos.mutable_unchecked<2>();
  for (int t = 0; t < T; ++t)
    for (int i = 0; i < 3; ++i) W(t, i) = m.waypoint_ee[t].position[i];
  py::dict d;
  d["joint_names"] = m.joint_names;
  d["duration"] = m.duration;
  d["times"] = ToArray(m.time);
  d["joints"] = Transposed(m.q);
  d["joint_velocities"] = Transposed(m.qd);
  d["reference"] = Transposed(m.q_ref);
  d["torques"] = Transposed(m.tau);
  d["ee_position"] = pos;
  d["ee_quaternion"] = quat;
  d["ee_velocity"] = vel;
  d["ee_direction"] = dir;
  d["waypoint_times"] = ToArray(m.waypoint_time);
  d["waypoint_joints"] = Transposed(m.waypoint_q);
  d["waypoint_ee_position"] = wpos;
  d["report"] = JsonToPy(ToJson(m.report));
  d["ok"] = m.report.ok();
  return d;
}

namespace {

std::string Shown(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

}  // namespace

double CheckArg(const char* name, double v, const Rule& rule) {
  if (!rule.Accepts(v))
    throw py::value_error(std::string(name) + ": expected " + rule.Describe(false) + ", got " +
                          Shown(v));
  return v;
}

int CheckWaypoints(int T, const char* name, bool zero_is_task) {
  if (T < 3 || T > kMaxWaypoints)
    throw py::value_error(std::string(name) + ": expected " +
                          (zero_is_task ? "0 (the task's) or " : "") + "3 to " +
                          std::to_string(kMaxWaypoints) + " waypoints, got " + std::to_string(T));
  return T;
}

int WaypointsOr(int T, int task_T, const char* name) {
  return T == 0 ? task_T : CheckWaypoints(T, name, true);
}

double DurationOr(double d, double task_s, const char* name) {
  if (d == 0) return task_s;
  if (!(d > 0 && d <= kMaxDuration && std::isfinite(d)) || d < 1e-3)
    throw py::value_error(std::string(name) + ": expected 0 (the task's) or 0.001 to " +
                          Shown(kMaxDuration) + " s, got " + Shown(d));
  return d;
}

const PyCost* CostArg(const py::object& cost, const char* name) {
  if (cost.is_none()) return nullptr;
  if (!py::isinstance<PyCost>(cost))
    throw py::type_error(std::string(name) +
                         ": expected a stylecost Cost (ssd(), load_cost(...), FeaturizedCost(...)) "
                         "or None, got " +
                         std::string(py::str(py::type::of(cost).attr("__name__"))));
  return &cost.cast<const PyCost&>();
}

}  // namespace stylecost::bindings
