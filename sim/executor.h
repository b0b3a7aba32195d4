// Tracked execution: a trajectory played on the MuJoCo arm with joint-space PD torque control.
//
// The reference is core's path (interpolation.h: the Catmull-Rom spline through the waypoints
// with zero velocity at both ends, the same path the planner checked), time-parameterized with
// the waypoints equally spaced over the duration. The control law at every physics step is
//   tau = qfrc_bias(q, qd) - qfrc_passive(q, qd) + M(q) qdd_ref + Kp (q_ref - q) + Kd (qd_ref - qd)
// clamped to the motors' torque limits: gravity, Coriolis and joint damping compensation, an
// inertia feedforward, and per-joint PD gains Kp = (2 pi f)^2 I_j, Kd = 2 zeta (2 pi f) I_j with
// I_j the joint's diagonal of M at the start (so that every joint has the same bandwidth and
// Kd dt / I_j stays far below explicit Euler's limit of 2).
//
// What the robot did is a TrackedMotion: the state at every control step and, sampled at the
// waypoint times, the end-effector states that style costs and raters read.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/trajectory.h"
#include "sim/mujoco_model.h"

namespace stylecost {

struct TrackingOptions {
  double frequency_hz = 10;  // PD bandwidth f (Hz)
  double damping_ratio = 1;  // zeta
  bool feedforward = true;   // add M(q) qdd_ref
  double hold_s = 0;         // keep tracking the goal for this long after the duration (s)
  double contact_depth = 0;  // a contact counts when MuJoCo's distance is below -depth (m)
};

// End-effector state in the world frame (z up, metres). `direction` is the site's z axis: where
// the hand points.
struct EeState {
  double time = 0;                                     // s
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // m
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d direction = Eigen::Vector3d::UnitZ();        // unit
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();          // m/s
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();  // rad/s
};

struct ContactEvent {
  std::string geom1, geom2, body1, body2;
  double first_time = 0, last_time = 0;  // s
  double min_distance = 0;               // most negative MuJoCo contact distance, m
  int steps = 0;                         // control steps in contact
};

struct TrackingReport {
  int steps = 0;                 // control steps simulated
  double dt = 0;                 // control (= physics) step, s
  double simulated_s = 0;        // simulated time, s
  double wall_time_s = 0;        // whole Execute call
  double step_time_us = 0;       // mean wall time per control step (control + mj_step)
  double real_time_factor = 0;   // simulated_s / wall_time_s
  double rms_joint_error = 0;    // rad, over all joints and steps
  double max_joint_error = 0;    // rad
  std::string max_error_joint;   // joint name of max_joint_error
  double rms_ee_error = 0;       // m, end-effector position vs the reference's
  double max_ee_error = 0;       // m
  double final_joint_error = 0;  // rad, max over joints at the last step
  std::vector<ContactEvent> contacts;
  int saturated_steps = 0;                 // steps with at least one torque clamped
  std::vector<int> saturated_joint_steps;  // per joint
  std::vector<std::string> warnings;       // MuJoCo warnings (instability, resets)
  bool collided() const { return !contacts.empty(); }
  bool saturated() const { return saturated_steps > 0; }
  bool ok() const { return !collided() && !saturated() && warnings.empty(); }
  std::string Summary() const;  // one line a person can act on
};

// What the robot did. Column k of the D x N matrices is control step k at time[k].
struct TrackedMotion {
  std::vector<std::string> joint_names;
  std::string model;              // the MJCF file
  double duration = 0;            // the trajectory's duration, s (time may extend past it: hold)
  Eigen::VectorXd time;           // N, s
  Eigen::MatrixXd q, qd;          // D x N, rad and rad/s
  Eigen::MatrixXd q_ref, qd_ref;  // D x N, the reference
  Eigen::MatrixXd tau;            // D x N, applied joint torque (after clamping), N m
  std::vector<EeState> ee;        // N
  // At the waypoint times t_i = i * duration / (T - 1) (interpolated between control steps).
  Eigen::VectorXd waypoint_time;     // T, s
  Eigen::MatrixXd waypoint_q;        // D x T, tracked joints
  std::vector<EeState> waypoint_ee;  // T
  TrackingReport report;

  int num_steps() const { return static_cast<int>(time.size()); }
  // State at any time t (s), linearly interpolated between control steps (orientation: slerp),
  // clamped to the recorded span.
  Eigen::VectorXd JointsAt(double t) const;
  EeState EeAt(double t) const;
};

// Plays `traj` on the model, starting at rest at its first waypoint. Throws InputError when the
// trajectory does not fit the model (joint count, limits are not checked: the report shows).
TrackedMotion Execute(const MujocoModel& model, const Trajectory& traj,
                      const TrackingOptions& options = {});

// MuJoCo's own cost of one mj_step on this model (us, mean): the physical floor of Execute.
// Replays the motion's recorded torques open loop with plain mj_step from its first state (the
// same configurations, so the same contact candidates), without control or recording.
double MeasureMjStepUs(const MujocoModel& model, const TrackedMotion& motion);

// Files: format "stylecost.tracked", version 1 (JSON). Written atomically.
nlohmann::json ToJson(const TrackingReport& r);
nlohmann::json ToJson(const TrackedMotion& m);
void WriteTrackedFile(const std::string& path, const TrackedMotion& m,
                      const nlohmann::json& provenance = nlohmann::json::object());
// Throws InputError naming the file and field.
TrackedMotion ReadTrackedFile(const std::string& path);

}  // namespace stylecost
