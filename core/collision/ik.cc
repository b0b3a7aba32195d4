#include "core/collision/ik.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <sstream>

namespace stylecost {
namespace {

struct Errors {
  Eigen::VectorXd r;  // residual
  double pos = 0, ang = 0;
};

// Residual of q against the target: position (m) and orientation (rad), plus its Jacobian.
Errors Residual(const RobotModel& robot, const KinematicsData& kin, const EeTarget& tg,
                Eigen::MatrixXd* J) {
  const Eigen::Isometry3d X = kin.EePose(robot);
  const int D = robot.dof();
  Errors e;
  const int nr = tg.orientation ? 6 : (tg.direction ? 6 : 3);
  e.r.setZero(nr);
  e.r.head<3>() = tg.position - X.translation();
  e.pos = e.r.head<3>().norm();
  Eigen::MatrixXd Jp(3, D), Jr(3, D);
  kin.PointJacobian(robot, robot.ee_body, X.translation(), Jp);
  kin.RotationJacobian(robot, robot.ee_body, Jr);
  if (J) {
    J->setZero(nr, D);
    J->topRows<3>() = Jp;
  }
  if (tg.orientation) {
    const Eigen::AngleAxisd aa(tg.orientation->toRotationMatrix() * X.linear().transpose());
    e.r.tail<3>() = aa.angle() * aa.axis();
    e.ang = std::abs(aa.angle());
    if (J) J->bottomRows<3>() = Jr;
  } else if (tg.direction) {
    const Eigen::Vector3d z = X.linear().col(2);
    e.r.tail<3>() = *tg.direction - z;
    e.ang = std::acos(std::clamp(z.dot(*tg.direction), -1.0, 1.0));
    if (J)
      for (int j = 0; j < D; ++j) J->block<3, 1>(3, j) = Eigen::Vector3d(Jr.col(j)).cross(z);
  }
  return e;
}

}  // namespace

IkResult SolveIk(CollisionChecker* checker, const EeTarget& target, const Eigen::VectorXd& seed,
                 std::mt19937_64* rng, const IkOptions& opt) {
  const RobotModel& robot = checker->world().robot;
  const int D = robot.dof();
  IkResult best;
  best.position_error = 1e9;
  std::string last_reason = "did not converge";
  Eigen::MatrixXd J;
  for (int attempt = 0; attempt < opt.max_attempts; ++attempt) {
    Eigen::VectorXd q(D);
    if (attempt == 0) {
      q = seed;
    } else {
      for (int j = 0; j < D; ++j) {
        // Continuous joints: draw within one turn of the seed to avoid needless winding.
        const double lo = std::max(robot.lower[j], seed[j] - M_PI);
        const double hi = std::min(robot.upper[j], seed[j] + M_PI);
        q[j] = std::uniform_real_distribution<double>(lo, hi)(*rng);
      }
    }
    double lambda = 1e-2;
    Errors e;
    for (int it = 0; it < opt.max_iterations; ++it) {
      checker->SetConfiguration(q);
      e = Residual(robot, checker->kinematics(), target, &J);
      if (e.pos < opt.position_tol && e.ang < opt.angle_tol) break;
      // Levenberg-Marquardt step, clamped to the limits; damping adapts to progress.
      const Eigen::MatrixXd A = J.transpose() * J + lambda * Eigen::MatrixXd::Identity(D, D);
      Eigen::VectorXd dq = A.ldlt().solve(J.transpose() * e.r);
      const double n = dq.norm();
      if (n > 0.5) dq *= 0.5 / n;
      const Eigen::VectorXd qn = (q + dq).cwiseMax(robot.lower).cwiseMin(robot.upper);
      checker->SetConfiguration(qn);
      const Errors en = Residual(robot, checker->kinematics(), target, nullptr);
      if (en.r.squaredNorm() < e.r.squaredNorm()) {
        q = qn;
        lambda = std::max(1e-9, lambda * 0.3);
      } else {
        lambda = std::min(1e3, lambda * 4);
      }
    }
    checker->SetConfiguration(q);
    e = Residual(robot, checker->kinematics(), target, nullptr);
    const bool reached = e.pos < opt.position_tol && e.ang < opt.angle_tol;
    double clearance = 1e9;
    if (reached) {
      int pair = -1;
      clearance = checker->MinDistance(&pair, 1e9);
      if (clearance >= opt.min_clearance) {
        best.success = true;
        best.q = q;
        best.position_error = e.pos;
        best.angle_error = e.ang;
        best.clearance = clearance;
        best.attempts = attempt + 1;
        return best;
      }
      std::ostringstream os;
      os << "reachable only in collision (" << checker->world().PairName(pair) << " at "
         << clearance << " m)";
      last_reason = os.str();
    }
    if (e.pos + 0.1 * e.ang < best.position_error + 0.1 * best.angle_error) {
      best.q = q;
      best.position_error = e.pos;
      best.angle_error = e.ang;
      best.clearance = clearance;
    }
  }
  best.attempts = opt.max_attempts;
  std::ostringstream os;
  os << "unreachable: best position error " << best.position_error << " m, orientation error "
     << best.angle_error << " rad after " << opt.max_attempts << " seeded attempts (" << last_reason
     << ")";
  best.message = os.str();
  return best;
}

}  // namespace stylecost
