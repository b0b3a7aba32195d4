// The parts of Execute (sim/executor.h), internal to sim/: the PD controller with gravity and
// bias compensation and motor limits, the recorder of the tracked states and tracking errors,
// and the log of contacts deeper than a threshold.
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

#include "core/interpolation.h"
#include "sim/executor.h"

namespace stylecost {

// Computed-torque PD: tau = M(q) ([qdd_ref +] w^2 (q_ref - q) + 2 zeta w (qd_ref - qd)) + bias -
// passive, clamped to the motors' ranges; M(q) the joint-space inertia (with armature) at every
// step, w = 2 pi frequency_hz. Every joint-space mode then has bandwidth w: gains from the
// diagonal of M alone drove the Panda's coupled joints 1 and 3 unstable under explicit Euler
// (their counter-rotation moves little inertia: 87 N m chatter within 0.1 s).
class PdController {
 public:
  // d must hold the start configuration after mj_forward. Throws InputError for a joint without
  // a motor.
  PdController(const mjModel* m, const mjData* d, const RobotModel& robot, const std::string& path,
               const TrackingOptions& o);
  // Sets d->ctrl for the reference at this step (after mj_step1); returns the applied joint
  // torques (N m) in *tau; counts saturated joints in *report.
  void Apply(const mjModel* m, mjData* d, const PathState& ref, Eigen::VectorXd* tau,
             TrackingReport* report);

 private:
  int D_;
  bool feedforward_;
  std::vector<int> motor_;          // actuator of each joint
  Eigen::VectorXd lo_, hi_, gear_;  // joint torque limits (N m), gears
  double kp_ = 0, kd_ = 0;  // w^2 (1/s^2), 2 zeta w (1/s)
  Eigen::VectorXd qdd_full_, Mqdd_;
};

// Writes the tracked states into a TrackedMotion of N steps and accumulates the tracking errors.
class MotionRecorder {
 public:
  MotionRecorder(const mjModel* m, const RobotModel& robot, int N, TrackedMotion* out);
  void Record(int k, double t, const mjModel* m, mjData* d, const PathState& ref,
              const Eigen::VectorXd& tau);
  void Finish(int N);  // RMS errors into the report

 private:
  const RobotModel& robot_;
  TrackedMotion* out_;
  int ee_site_;
  KinematicsData kin_;
  Eigen::VectorXd err_;
  double sum_e2_ = 0, sum_ee2_ = 0;
};

// Contacts deeper than depth (m), one event per geom pair: first and last time, steps, depth.
class ContactLog {
 public:
  explicit ContactLog(double depth) : depth_(depth) {}
  void Add(const mjModel* m, const mjData* d, double t);
  std::vector<ContactEvent> Events() const;  // by first time

 private:
  double depth_;
  std::map<std::pair<int, int>, ContactEvent> events_;
};

}  // namespace stylecost
