#include "sim/executor.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <sstream>

#include "core/error.h"
#include "core/file_util.h"
#include "core/interpolation.h"
#include "core/kinematics.h"
#include "sim/mj_data.h"
#include "sim/tracking.h"

namespace stylecost {
namespace {

const char* WarningName(int i) {
  switch (i) {
    case mjWARN_INERTIA:
      return "inertia";
    case mjWARN_CONTACTFULL:
      return "contact buffer full";
    case mjWARN_CNSTRFULL:
      return "constraint buffer full";
    case mjWARN_VGEOMFULL:
      return "visual geom buffer full";
    case mjWARN_BADQPOS:
      return "bad qpos (simulation reset)";
    case mjWARN_BADQVEL:
      return "bad qvel (simulation reset)";
    case mjWARN_BADQACC:
      return "bad qacc (unstable; simulation reset)";
    default:
      return "warning";
  }
}

EeState Lerp(const EeState& a, const EeState& b, double w) {
  EeState e;
  e.time = (1 - w) * a.time + w * b.time;
  e.position = (1 - w) * a.position + w * b.position;
  e.orientation = a.orientation.slerp(w, b.orientation);
  e.direction = e.orientation * Eigen::Vector3d::UnitZ();
  e.velocity = (1 - w) * a.velocity + w * b.velocity;
  e.angular_velocity = (1 - w) * a.angular_velocity + w * b.angular_velocity;
  return e;
}

// Index k and weight w with time(k) <= t <= time(k+1), clamped.
void Bracket(const Eigen::VectorXd& time, double t, int* k, double* w) {
  const int n = static_cast<int>(time.size());
  if (n == 0) throw std::logic_error("TrackedMotion: no samples");
  if (n == 1 || t <= time[0]) {
    *k = 0;
    *w = 0;
    return;
  }
  if (t >= time[n - 1]) {
    *k = n - 2;
    *w = 1;
    return;
  }
  const double* p = std::upper_bound(time.data(), time.data() + n, t);
  *k = static_cast<int>(p - time.data()) - 1;
  *w = (t - time[*k]) / (time[*k + 1] - time[*k]);
}

}  // namespace

std::string TrackingReport::Summary() const {
  std::ostringstream os;
  os.precision(3);
  os << (ok() ? "tracked" : "tracked with problems") << ": " << steps << " steps of " << dt * 1e3
     << " ms, rms joint error " << rms_joint_error << " rad, max " << max_joint_error << " rad ("
     << max_error_joint << "), max end-effector error " << max_ee_error * 1e3 << " mm";
  if (collided()) {
    os << "; COLLIDED: ";
    for (size_t i = 0; i < contacts.size() && i < 3; ++i)
      os << (i ? ", " : "") << contacts[i].body1 << "/" << contacts[i].body2 << " ("
         << contacts[i].geom1 << "/" << contacts[i].geom2 << ") from t=" << contacts[i].first_time
         << " s, depth " << -contacts[i].min_distance * 1e3 << " mm";
    if (contacts.size() > 3) os << " and " << contacts.size() - 3 << " more";
  }
  if (saturated()) os << "; TORQUE SATURATED in " << saturated_steps << " steps";
  for (const auto& w : warnings) os << "; MuJoCo warning: " << w;
  return os.str();
}

Eigen::VectorXd TrackedMotion::JointsAt(double t) const {
  int k;
  double w;
  Bracket(time, t, &k, &w);
  if (num_steps() == 1) return q.col(0);
  return (1 - w) * q.col(k) + w * q.col(k + 1);
}

EeState TrackedMotion::EeAt(double t) const {
  int k;
  double w;
  Bracket(time, t, &k, &w);
  if (num_steps() == 1) return ee[0];
  EeState e = Lerp(ee[k], ee[k + 1], w);
  e.time = t;
  return e;
}

TrackedMotion Execute(const MujocoModel& model, const Trajectory& traj, const TrackingOptions& o) {
  const auto t_start = std::chrono::steady_clock::now();
  const mjModel* m = model.model();
  const RobotModel& robot = model.world().robot;
  const int D = robot.dof();
  traj.Validate("trajectory");
  if (traj.dof() != D)
    throw InputError("trajectory has " + std::to_string(traj.dof()) + " joints but model " +
                     model.path() + " has " + std::to_string(D));
  if (!(o.frequency_hz > 0) || !(o.damping_ratio > 0) || !(o.hold_s >= 0))
    throw InputError("tracking options: frequency_hz and damping_ratio must be > 0, hold_s >= 0");
  MjDataPtr data(mj_makeData(m));
  mjData* d = data.get();
  const Eigen::MatrixXd& x = traj.waypoints;
  for (int j = 0; j < D; ++j) d->qpos[j] = x(j, 0);
  mj_forward(m, d);
  PdController pd(m, d, robot, model.path(), o);
  const double dt = m->opt.timestep;
  const int N = static_cast<int>(std::floor((traj.duration + o.hold_s) / dt + 1e-9)) + 1;
  TrackedMotion out;
  out.model = model.path();
  out.duration = traj.duration;
  TrackingReport& r = out.report;
  r.dt = dt;
  MotionRecorder recorder(m, robot, N, &out);
  ContactLog contacts(o.contact_depth);
  for (int j = 0; j < m->nv; ++j) d->qvel[j] = 0;
  TakeMujocoWarnings();
  PathState ref;
  Eigen::VectorXd tau(D);
  const auto t_loop = std::chrono::steady_clock::now();
  for (int k = 0; k < N; ++k) {
    const double t = k * dt;
    d->time = t;
    mj_step1(m, d);  // kinematics, inertia, collision, velocities, passive and bias forces at t
    PathAtTime(x, traj.duration, t, &ref);
    pd.Apply(m, d, ref, &tau, &r);
    recorder.Record(k, t, m, d, ref, tau);
    contacts.Add(m, d, t);
    if (k + 1 < N) mj_step2(m, d);  // integrate to t + dt
  }
  const auto t_end = std::chrono::steady_clock::now();
  r.steps = N;
  r.simulated_s = (N - 1) * dt;
  r.step_time_us = 1e6 * std::chrono::duration<double>(t_end - t_loop).count() / N;
  recorder.Finish(N);
  r.contacts = contacts.Events();
  for (int i = 0; i < mjNWARNING; ++i)
    if (d->warning[i].number > 0)
      r.warnings.push_back(std::string(WarningName(i)) + " (" +
                           std::to_string(d->warning[i].number) + " times)");
  for (const auto& s : TakeMujocoWarnings()) r.warnings.push_back(s);
  // Samples at the waypoint times.
  const int T = traj.num_waypoints();
  out.waypoint_time.resize(T);
  out.waypoint_q.resize(D, T);
  out.waypoint_ee.resize(T);
  for (int i = 0; i < T; ++i) {
    const double ti = traj.time(i);
    out.waypoint_time[i] = ti;
    out.waypoint_q.col(i) = out.JointsAt(ti);
    out.waypoint_ee[i] = out.EeAt(ti);
  }
  r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  r.real_time_factor = r.simulated_s / r.wall_time_s;
  return out;
}

double MeasureMjStepUs(const MujocoModel& model, const TrackedMotion& motion) {
  const mjModel* m = model.model();
  MjDataPtr data(mj_makeData(m));
  mjData* d = data.get();
  const int D = static_cast<int>(motion.q.rows());
  if (D > m->nq || motion.num_steps() < 2) throw std::invalid_argument("MeasureMjStepUs: motion");
  std::vector<int> motor(D, -1);
  for (int a = 0; a < m->nu; ++a)
    if (m->actuator_trntype[a] == mjTRN_JOINT && m->actuator_trnid[2 * a] < D)
      motor[m->actuator_trnid[2 * a]] = a;
  for (int j = 0; j < D; ++j) d->qpos[j] = motion.q(j, 0);
  mj_forward(m, d);
  const int N = motion.num_steps();
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < N; ++k) {
    for (int j = 0; j < D; ++j)
      if (motor[j] >= 0) d->ctrl[motor[j]] = motion.tau(j, k) / m->actuator_gear[6 * motor[j]];
    mj_step(m, d);
  }
  return 1e6 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / N;
}

// ---------------------------------------------------------------------------------------------
// Files.

namespace {

nlohmann::json Columns(const Eigen::MatrixXd& a) {
  nlohmann::json out = nlohmann::json::array();
  for (int k = 0; k < a.cols(); ++k)
    out.push_back(std::vector<double>(a.col(k).data(), a.col(k).data() + a.rows()));
  return out;
}

nlohmann::json EeJson(const std::vector<EeState>& ee) {
  nlohmann::json pos = nlohmann::json::array(), quat = nlohmann::json::array(),
                 dir = nlohmann::json::array(), vel = nlohmann::json::array(),
                 ang = nlohmann::json::array();
  for (const EeState& e : ee) {
    pos.push_back({e.position.x(), e.position.y(), e.position.z()});
    quat.push_back({e.orientation.w(), e.orientation.x(), e.orientation.y(), e.orientation.z()});
    dir.push_back({e.direction.x(), e.direction.y(), e.direction.z()});
    vel.push_back({e.velocity.x(), e.velocity.y(), e.velocity.z()});
    ang.push_back({e.angular_velocity.x(), e.angular_velocity.y(), e.angular_velocity.z()});
  }
  return {{"position_m", pos},
          {"quat_wxyz", quat},
          {"direction", dir},
          {"velocity_m_s", vel},
          {"angular_velocity_rad_s", ang}};
}

// Strict reader helpers: every error names the file and the field.
struct Reader {
  std::string path;
  [[noreturn]] void Fail(const std::string& field, const std::string& what) const {
    throw InputError(path + ": " + field + ": " + what);
  }
  const nlohmann::json& Get(const nlohmann::json& j, const std::string& parent,
                            const std::string& k) const {
    if (!j.is_object() || !j.contains(k))
      throw InputError(path + ": missing field '" + (parent.empty() ? k : parent + "." + k) + "'");
    return j.at(k);
  }
  double Number(const nlohmann::json& v, const std::string& field) const {
    if (!v.is_number()) Fail(field, "expected a number");
    const double x = v.get<double>();
    if (!std::isfinite(x)) Fail(field, "expected a finite number");
    return x;
  }
  // rows x N matrix from an array of N arrays of `rows` numbers.
  Eigen::MatrixXd Matrix(const nlohmann::json& v, const std::string& field, int rows,
                         int cols) const {
    if (!v.is_array() || (cols >= 0 && static_cast<int>(v.size()) != cols))
      Fail(field, "expected an array of " + std::to_string(cols) + " entries");
    Eigen::MatrixXd a(rows, v.size());
    for (size_t k = 0; k < v.size(); ++k) {
      const std::string f = field + "[" + std::to_string(k) + "]";
      if (!v[k].is_array() || static_cast<int>(v[k].size()) != rows)
        Fail(f, "expected " + std::to_string(rows) + " numbers");
      for (int i = 0; i < rows; ++i) a(i, k) = Number(v[k][i], f + "[" + std::to_string(i) + "]");
    }
    return a;
  }
  std::vector<EeState> Ee(const nlohmann::json& j, const std::string& field,
                          const Eigen::VectorXd& time) const {
    const int n = static_cast<int>(time.size());
    const Eigen::MatrixXd p = Matrix(Get(j, field, "position_m"), field + ".position_m", 3, n);
    const Eigen::MatrixXd q = Matrix(Get(j, field, "quat_wxyz"), field + ".quat_wxyz", 4, n);
    const Eigen::MatrixXd v = Matrix(Get(j, field, "velocity_m_s"), field + ".velocity_m_s", 3, n);
    const Eigen::MatrixXd w =
        Matrix(Get(j, field, "angular_velocity_rad_s"), field + ".angular_velocity_rad_s", 3, n);
    std::vector<EeState> ee(n);
    for (int k = 0; k < n; ++k) {
      ee[k].time = time[k];
      ee[k].position = p.col(k);
      const Eigen::Quaterniond quat(q(0, k), q(1, k), q(2, k), q(3, k));
      if (std::abs(quat.norm() - 1) > 1e-6)
        Fail(field + ".quat_wxyz[" + std::to_string(k) + "]", "expected a unit quaternion");
      ee[k].orientation = quat.normalized();
      ee[k].direction = ee[k].orientation * Eigen::Vector3d::UnitZ();
      ee[k].velocity = v.col(k);
      ee[k].angular_velocity = w.col(k);
    }
    return ee;
  }
};

}  // namespace

nlohmann::json ToJson(const TrackingReport& r) {
  nlohmann::json contacts = nlohmann::json::array();
  for (const auto& c : r.contacts)
    contacts.push_back({{"geom1", c.geom1},
                        {"geom2", c.geom2},
                        {"body1", c.body1},
                        {"body2", c.body2},
                        {"first_time_s", c.first_time},
                        {"last_time_s", c.last_time},
                        {"min_distance_m", c.min_distance},
                        {"steps", c.steps}});
  return {{"ok", r.ok()},
          {"steps", r.steps},
          {"dt_s", r.dt},
          {"simulated_s", r.simulated_s},
          {"wall_time_s", r.wall_time_s},
          {"step_time_us", r.step_time_us},
          {"real_time_factor", r.real_time_factor},
          {"rms_joint_error_rad", r.rms_joint_error},
          {"max_joint_error_rad", r.max_joint_error},
          {"max_error_joint", r.max_error_joint},
          {"rms_ee_error_m", r.rms_ee_error},
          {"max_ee_error_m", r.max_ee_error},
          {"final_joint_error_rad", r.final_joint_error},
          {"collided", r.collided()},
          {"contacts", contacts},
          {"saturated", r.saturated()},
          {"saturated_steps", r.saturated_steps},
          {"saturated_joint_steps", r.saturated_joint_steps},
          {"warnings", r.warnings},
          {"summary", r.Summary()}};
}

nlohmann::json ToJson(const TrackedMotion& m) {
  std::vector<double> time(m.time.data(), m.time.data() + m.time.size());
  std::vector<double> wt(m.waypoint_time.data(), m.waypoint_time.data() + m.waypoint_time.size());
  return {{"format", "stylecost.tracked"},
          {"version", 1},
          {"joint_names", m.joint_names},
          {"model", m.model},
          {"duration_s", m.duration},
          {"report", ToJson(m.report)},
          {"waypoints",
           {{"time_s", wt}, {"q_rad", Columns(m.waypoint_q)}, {"ee", EeJson(m.waypoint_ee)}}},
          {"steps",
           {{"time_s", time},
            {"q_rad", Columns(m.q)},
            {"qd_rad_s", Columns(m.qd)},
            {"q_ref_rad", Columns(m.q_ref)},
            {"qd_ref_rad_s", Columns(m.qd_ref)},
            {"tau_nm", Columns(m.tau)},
            {"ee", EeJson(m.ee)}}}};
}

void WriteTrackedFile(const std::string& path, const TrackedMotion& m,
                      const nlohmann::json& provenance) {
  nlohmann::json j = ToJson(m);
  if (!provenance.empty()) j["provenance"] = provenance;
  WriteFileAtomic(path, j.dump() + "\n");
}

TrackedMotion ReadTrackedFile(const std::string& path) {
  const nlohmann::json j = ReadJsonFile(path);
  Reader rd{path};
  if (rd.Get(j, "", "format") != "stylecost.tracked")
    rd.Fail("format", "expected \"stylecost.tracked\"");
  if (rd.Get(j, "", "version") != 1) rd.Fail("version", "expected 1");
  TrackedMotion m;
  const auto& names = rd.Get(j, "", "joint_names");
  if (!names.is_array() || names.empty()) rd.Fail("joint_names", "expected an array of strings");
  for (const auto& n : names) {
    if (!n.is_string()) rd.Fail("joint_names", "expected an array of strings");
    m.joint_names.push_back(n.get<std::string>());
  }
  const int D = static_cast<int>(m.joint_names.size());
  if (!rd.Get(j, "", "model").is_string()) rd.Fail("model", "expected a string");
  m.model = j["model"].get<std::string>();
  m.duration = rd.Number(rd.Get(j, "", "duration_s"), "duration_s");
  if (!(m.duration > 0)) rd.Fail("duration_s", "expected a positive number of seconds");
  auto times = [&](const nlohmann::json& v, const std::string& field) {
    if (!v.is_array() || v.empty()) rd.Fail(field, "expected a non-empty array of times (s)");
    Eigen::VectorXd t(v.size());
    for (size_t k = 0; k < v.size(); ++k) {
      t[k] = rd.Number(v[k], field + "[" + std::to_string(k) + "]");
      if (k > 0 && !(t[k] > t[k - 1])) rd.Fail(field, "expected increasing times");
    }
    return t;
  };
  const auto& steps = rd.Get(j, "", "steps");
  m.time = times(rd.Get(steps, "steps", "time_s"), "steps.time_s");
  const int N = static_cast<int>(m.time.size());
  m.q = rd.Matrix(rd.Get(steps, "steps", "q_rad"), "steps.q_rad", D, N);
  m.qd = rd.Matrix(rd.Get(steps, "steps", "qd_rad_s"), "steps.qd_rad_s", D, N);
  m.q_ref = rd.Matrix(rd.Get(steps, "steps", "q_ref_rad"), "steps.q_ref_rad", D, N);
  m.qd_ref = rd.Matrix(rd.Get(steps, "steps", "qd_ref_rad_s"), "steps.qd_ref_rad_s", D, N);
  m.tau = rd.Matrix(rd.Get(steps, "steps", "tau_nm"), "steps.tau_nm", D, N);
  m.ee = rd.Ee(rd.Get(steps, "steps", "ee"), "steps.ee", m.time);
  const auto& wp = rd.Get(j, "", "waypoints");
  m.waypoint_time = times(rd.Get(wp, "waypoints", "time_s"), "waypoints.time_s");
  const int T = static_cast<int>(m.waypoint_time.size());
  m.waypoint_q = rd.Matrix(rd.Get(wp, "waypoints", "q_rad"), "waypoints.q_rad", D, T);
  m.waypoint_ee = rd.Ee(rd.Get(wp, "waypoints", "ee"), "waypoints.ee", m.waypoint_time);
  // The report: the figures, not the contacts' details, are needed to reuse a file.
  const auto& rep = rd.Get(j, "", "report");
  TrackingReport& r = m.report;
  r.steps = N;
  r.dt = rd.Number(rd.Get(rep, "report", "dt_s"), "report.dt_s");
  r.simulated_s = rd.Number(rd.Get(rep, "report", "simulated_s"), "report.simulated_s");
  r.rms_joint_error =
      rd.Number(rd.Get(rep, "report", "rms_joint_error_rad"), "report.rms_joint_error_rad");
  r.max_joint_error =
      rd.Number(rd.Get(rep, "report", "max_joint_error_rad"), "report.max_joint_error_rad");
  r.max_ee_error = rd.Number(rd.Get(rep, "report", "max_ee_error_m"), "report.max_ee_error_m");
  r.saturated_steps = static_cast<int>(
      rd.Number(rd.Get(rep, "report", "saturated_steps"), "report.saturated_steps"));
  for (const auto& c : rd.Get(rep, "report", "contacts")) {
    ContactEvent ev;
    ev.geom1 = c.value("geom1", "");
    ev.geom2 = c.value("geom2", "");
    ev.body1 = c.value("body1", "");
    ev.body2 = c.value("body2", "");
    ev.first_time = c.value("first_time_s", 0.0);
    ev.last_time = c.value("last_time_s", 0.0);
    ev.min_distance = c.value("min_distance_m", 0.0);
    ev.steps = c.value("steps", 0);
    r.contacts.push_back(ev);
  }
  for (const auto& w : rd.Get(rep, "report", "warnings"))
    r.warnings.push_back(w.get<std::string>());
  return m;
}

}  // namespace stylecost
