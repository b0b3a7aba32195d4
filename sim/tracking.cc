#include "sim/tracking.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace stylecost {

PdController::PdController(const mjModel* m, const mjData* d, const RobotModel& robot,
                           const std::string& path, const TrackingOptions& o)
    : D_(robot.dof()), feedforward_(o.feedforward), motor_(robot.dof(), -1) {
  // Motor of each joint (gear g: joint torque = g * ctrl).
  for (int a = 0; a < m->nu; ++a)
    if (m->actuator_trntype[a] == mjTRN_JOINT && m->actuator_trnid[2 * a] < D_)
      motor_[m->actuator_trnid[2 * a]] = a;
  lo_.resize(D_);
  hi_.resize(D_);
  gear_.resize(D_);
  for (int j = 0; j < D_; ++j) {
    const int a = motor_[j];
    if (a < 0)
      throw InputError(path + ": joint " + robot.joint_names[j] +
                       " has no motor (expected one <motor joint=...> per joint)");
    gear_[j] = m->actuator_gear[6 * a];
    const bool lim = m->actuator_ctrllimited[a];
    const double c0 = lim ? m->actuator_ctrlrange[2 * a] : -INFINITY;
    const double c1 = lim ? m->actuator_ctrlrange[2 * a + 1] : INFINITY;
    lo_[j] = std::min(gear_[j] * c0, gear_[j] * c1);
    hi_[j] = std::max(gear_[j] * c0, gear_[j] * c1);
  }
  const double w = 2 * M_PI * o.frequency_hz;
  kp_ = w * w;
  kd_ = 2 * o.damping_ratio * w;
  qdd_full_.resize(m->nv);
  Mqdd_.resize(m->nv);
}

void PdController::Apply(const mjModel* m, mjData* d, const PathState& ref, Eigen::VectorXd* tau,
                         TrackingReport* r) {
  Eigen::Map<const Eigen::VectorXd> q(d->qpos, D_), qd(d->qvel, D_);
  qdd_full_.setZero();
  qdd_full_.head(D_) = kp_ * (ref.q - q) + kd_ * (ref.qd - qd);
  if (feedforward_) qdd_full_.head(D_) += ref.qdd;
  mj_mulM(m, d, Mqdd_.data(), qdd_full_.data());
  *tau = Mqdd_.head(D_);
  for (int j = 0; j < D_; ++j) (*tau)[j] += d->qfrc_bias[j] - d->qfrc_passive[j];
  bool sat = false;
  for (int j = 0; j < D_; ++j) {
    const double c = std::clamp((*tau)[j], lo_[j], hi_[j]);
    if (c != (*tau)[j]) {
      sat = true;
      r->saturated_joint_steps[j]++;
    }
    (*tau)[j] = c;
    d->ctrl[motor_[j]] = c / gear_[j];
  }
  r->saturated_steps += sat;
}

MotionRecorder::MotionRecorder(const mjModel* m, const RobotModel& robot, int N, TrackedMotion* out)
    : robot_(robot), out_(out), ee_site_(mj_name2id(m, mjOBJ_SITE, "ee")) {
  const int D = robot.dof();
  out->joint_names = robot.joint_names;
  out->time.resize(N);
  out->q.resize(D, N);
  out->qd.resize(D, N);
  out->q_ref.resize(D, N);
  out->qd_ref.resize(D, N);
  out->tau.resize(D, N);
  out->ee.resize(N);
  out->report.saturated_joint_steps.assign(D, 0);
}

void MotionRecorder::Record(int k, double t, const mjModel* m, mjData* d, const PathState& ref,
                            const Eigen::VectorXd& tau) {
  const int D = robot_.dof();
  Eigen::Map<const Eigen::VectorXd> q(d->qpos, D), qd(d->qvel, D);
  TrackingReport& r = out_->report;
  out_->time[k] = t;
  out_->q.col(k) = q;
  out_->qd.col(k) = qd;
  out_->q_ref.col(k) = ref.q;
  out_->qd_ref.col(k) = ref.qd;
  out_->tau.col(k) = tau;
  EeState& e = out_->ee[k];
  e.time = t;
  e.position = Eigen::Vector3d(d->site_xpos + 3 * ee_site_);
  const Eigen::Matrix3d R =
      Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->site_xmat + 9 * ee_site_);
  e.orientation = Eigen::Quaterniond(R).normalized();
  e.direction = R.col(2);
  double vel6[6];
  mj_objectVelocity(m, d, mjOBJ_SITE, ee_site_, vel6, 0);  // [angular; linear], world axes
  e.angular_velocity = Eigen::Vector3d(vel6[0], vel6[1], vel6[2]);
  e.velocity = Eigen::Vector3d(vel6[3], vel6[4], vel6[5]);
  err_ = (ref.q - q).cwiseAbs();
  sum_e2_ += err_.squaredNorm();
  int jmax;
  const double emax = err_.maxCoeff(&jmax);
  if (emax > r.max_joint_error) {
    r.max_joint_error = emax;
    r.max_error_joint = robot_.joint_names[jmax];
  }
  r.final_joint_error = emax;  // the last step's stays
  kin_.Compute(robot_, ref.q);
  const double ee_err = (kin_.EePose(robot_).translation() - e.position).norm();
  sum_ee2_ += ee_err * ee_err;
  r.max_ee_error = std::max(r.max_ee_error, ee_err);
}

void MotionRecorder::Finish(int N) {
  TrackingReport& r = out_->report;
  r.rms_joint_error = std::sqrt(sum_e2_ / (static_cast<double>(N) * robot_.dof()));
  r.rms_ee_error = std::sqrt(sum_ee2_ / N);
}

void ContactLog::Add(const mjModel* m, const mjData* d, double t) {
  for (int c = 0; c < d->ncon; ++c) {
    const mjContact& con = d->contact[c];
    if (con.dist >= -depth_) continue;
    const auto key = std::minmax(con.geom1, con.geom2);
    auto [it, fresh] = events_.try_emplace(key);
    ContactEvent& ev = it->second;
    if (fresh) {
      auto name = [&](mjtObj type, int id) { return MjName(m, type, id); };
      ev.geom1 = name(mjOBJ_GEOM, key.first);
      ev.geom2 = name(mjOBJ_GEOM, key.second);
      ev.body1 = name(mjOBJ_BODY, m->geom_bodyid[key.first]);
      ev.body2 = name(mjOBJ_BODY, m->geom_bodyid[key.second]);
      ev.first_time = t;
      ev.min_distance = con.dist;
    }
    if (ev.last_time != t || fresh) ev.steps++;
    ev.last_time = t;
    ev.min_distance = std::min(ev.min_distance, static_cast<double>(con.dist));
  }
}

std::vector<ContactEvent> ContactLog::Events() const {
  std::vector<ContactEvent> out;
  for (const auto& [key, ev] : events_) out.push_back(ev);
  std::sort(out.begin(), out.end(), [](const ContactEvent& a, const ContactEvent& b) {
    return a.first_time < b.first_time;
  });
  return out;
}

}  // namespace stylecost
