#include "core/collision/ik.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <sstream>
#include <vector>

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

// Restarts reach the full +-pi spread around the seed at this attempt.
constexpr int kWidenAttempts = 8;

// Levenberg-Marquardt step. With `hold`, joints at a limit that the step would push past are
// held out of it (an active set, re-solved until no joint is added): a plain clamp keeps the
// blocked joints' share of the step, and the solve stalls against the limit.
Eigen::VectorXd LmStep(const RobotModel& robot, const Eigen::VectorXd& q, const Eigen::MatrixXd& J,
                       const Eigen::VectorXd& r, double lambda, bool hold) {
  const int D = robot.dof();
  constexpr double kAtLimit = 1e-9;  // rad
  Eigen::MatrixXd Jf = J;
  Eigen::VectorXd dq;
  for (int pass = 0; pass <= (hold ? D : 0); ++pass) {
    const Eigen::MatrixXd A = Jf.transpose() * Jf + lambda * Eigen::MatrixXd::Identity(D, D);
    dq = A.ldlt().solve(Jf.transpose() * r);  // a zero column gives dq_j = 0
    bool held = false;
    for (int j = 0; j < D; ++j) {
      if (Jf.col(j).isZero(0)) continue;
      if ((q[j] <= robot.lower[j] + kAtLimit && dq[j] < 0) ||
          (q[j] >= robot.upper[j] - kAtLimit && dq[j] > 0)) {
        Jf.col(j).setZero();
        held = true;
      }
    }
    if (!held) break;
  }
  return dq;
}

// Damped least squares from *q toward `tg` until within the tolerances or out of iterations;
// the damping adapts to progress.
void Converge(CollisionChecker* checker, const EeTarget& tg, int iterations, double pos_tol,
              double ang_tol, bool hold_limits, Eigen::VectorXd* q) {
  const RobotModel& robot = checker->world().robot;
  Eigen::MatrixXd J;
  double lambda = 1e-2;
  for (int it = 0; it < iterations; ++it) {
    checker->SetConfiguration(*q);
    const Errors e = Residual(robot, checker->kinematics(), tg, &J);
    if (e.pos < pos_tol && e.ang < ang_tol) return;
    Eigen::VectorXd dq = LmStep(robot, *q, J, e.r, lambda, hold_limits);
    const double n = dq.norm();
    if (n > 0.5) dq *= 0.5 / n;  // rad
    const Eigen::VectorXd qn = (*q + dq).cwiseMax(robot.lower).cwiseMin(robot.upper);
    checker->SetConfiguration(qn);
    const Errors en = Residual(robot, checker->kinematics(), tg, nullptr);
    if (en.r.squaredNorm() < e.r.squaredNorm()) {
      *q = qn;
      lambda = std::max(1e-9, lambda * 0.3);
    } else {
      lambda = std::min(1e3, lambda * 4);
    }
  }
}

// Targets on the straight line from the end effector's pose at `seed` to `tg` (positions
// linear, orientations by slerp), every kPathStep m or kPathTurn rad, `tg` excluded.
std::vector<EeTarget> PathTargets(const RobotModel& robot, CollisionChecker* checker,
                                  const Eigen::VectorXd& seed, const EeTarget& tg) {
  constexpr double kPathStep = 0.03;  // m
  constexpr double kPathTurn = 0.1;   // rad
  constexpr int kMaxSteps = 40;
  checker->SetConfiguration(seed);
  const Eigen::Isometry3d X0 = checker->kinematics().EePose(robot);
  const Eigen::Vector3d p0 = X0.translation();
  const Eigen::Quaterniond r0(X0.linear());
  const Eigen::Vector3d z0 = X0.linear().col(2);
  double turn = 0;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();
  if (tg.orientation) {
    turn = r0.angularDistance(*tg.orientation);
  } else if (tg.direction) {
    turn = std::acos(std::clamp(z0.dot(*tg.direction), -1.0, 1.0));
    const Eigen::Vector3d c = z0.cross(*tg.direction);
    axis = c.norm() > 1e-9 ? Eigen::Vector3d(c.normalized()) : z0.unitOrthogonal();
  }
  const double dist = (tg.position - p0).norm();
  const int steps = std::min(
      kMaxSteps, static_cast<int>(std::ceil(std::max(dist / kPathStep, turn / kPathTurn))));
  std::vector<EeTarget> out;
  for (int k = 1; k < steps; ++k) {
    const double t = static_cast<double>(k) / steps;
    EeTarget sub;
    sub.position = p0 + t * (tg.position - p0);
    if (tg.orientation) sub.orientation = r0.slerp(t, *tg.orientation);
    if (tg.direction) sub.direction = Eigen::AngleAxisd(t * turn, axis) * z0;
    out.push_back(sub);
  }
  return out;
}

}  // namespace

IkResult SolveIk(CollisionChecker* checker, const EeTarget& target, const Eigen::VectorXd& seed,
                 std::mt19937_64* rng, const IkOptions& opt) {
  const RobotModel& robot = checker->world().robot;
  const int D = robot.dof();
  IkResult best, found;
  best.position_error = 1e9;
  double found_far = 0;  // rad, the largest joint change of found.q from the seed
  int solutions = 0;
  std::string last_reason = "did not converge";
  for (int attempt = 0; attempt < opt.max_attempts; ++attempt) {
    Eigen::VectorXd q(D);
    if (attempt <= 1) {
      q = seed;
    } else {
      // Restarts widen around the seed (so the first success is a near one), up to one turn
      // each way by kWidenAttempts; continuous joints never wind further than that.
      const double half = M_PI * std::min(1.0, static_cast<double>(attempt - 1) / kWidenAttempts);
      for (int j = 0; j < D; ++j) {
        const double lo = std::max(robot.lower[j], seed[j] - half);
        const double hi = std::min(robot.upper[j], seed[j] + half);
        q[j] = std::uniform_real_distribution<double>(lo, hi)(*rng);
      }
    }
    if (attempt == 1) {
      // The seed again, now along the straight line of targets from the seed's own pose, so
      // that the solution stays on the seed's branch where the direct solve got stuck.
      for (const EeTarget& sub : PathTargets(robot, checker, seed, target))
        Converge(checker, sub, opt.max_iterations / 8, 10 * opt.position_tol, 10 * opt.angle_tol,
                 true, &q);
    }
    // The first, direct solve clamps its steps to the limits (as it always has: most solves end
    // here); the others hold joints at a limit out of the step.
    Converge(checker, target, opt.max_iterations, opt.position_tol, opt.angle_tol, attempt > 0, &q);
    checker->SetConfiguration(q);
    const Errors e = Residual(robot, checker->kinematics(), target, nullptr);
    const bool reached = e.pos < opt.position_tol && e.ang < opt.angle_tol;
    double clearance = 1e9;
    if (reached) {
      int pair = -1;
      clearance = checker->MinDistance(&pair, 1e9);
      if (clearance >= opt.min_clearance) {
        // The seed's own branch is taken at once; of restarts' solutions the nearest to the
        // seed (largest joint change) once `candidates` are found or the attempts run out.
        const double far = (q - seed).cwiseAbs().maxCoeff();
        found.solutions.push_back(q);
        if (!found.success || far < found_far) {
          found.success = true;
          found.q = q;
          found.position_error = e.pos;
          found.angle_error = e.ang;
          found.clearance = clearance;
          found.on_seed_branch = attempt <= 1;
          found_far = far;
        }
        found.attempts = attempt + 1;
        if ((attempt <= 1 && opt.take_seed_branch) || ++solutions >= opt.candidates) return found;
        continue;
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
  if (found.success) return found;
  best.attempts = opt.max_attempts;
  std::ostringstream os;
  os << "unreachable: best position error " << best.position_error << " m, orientation error "
     << best.angle_error << " rad after " << opt.max_attempts << " seeded attempts (" << last_reason
     << ")";
  best.message = os.str();
  return best;
}

}  // namespace stylecost
