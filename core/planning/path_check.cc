// The planner's dense path check (Planner::CheckPath, see optimizer.h).
#include <algorithm>
#include <cmath>

#include "core/interpolation.h"
#include "core/planning/optimizer.h"

namespace stylecost {

PathCheck Planner::CheckPath(const Eigen::Ref<const Eigen::MatrixXd>& x, double spacing,
                             Eigen::VectorXd* per_pair, Eigen::VectorXd* per_joint, double cap,
                             double stop_below) {
  PathCheck out;
  out.min_clearance = cap;
  const int T = static_cast<int>(x.cols());
  const RobotModel& r = world_.robot;
  const int P = static_cast<int>(world_.pairs.size());
  const int na = static_cast<int>(r.shapes.size());
  Eigen::VectorXd pp = Eigen::VectorXd::Constant(P, cap);
  Eigen::VectorXd pj = Eigen::VectorXd::Constant(r.dof(), 1e9);
  std::vector<Eigen::Isometry3d> last(na);
  // Conservative advancement: a pair whose distance was d at its last evaluation, with every
  // point of its shapes moved by at most `moved` since (the sum of both shapes' step travels;
  // an obstacle does not move), is still >= d - moved apart. While that bound exceeds the
  // pair's smallest distance so far it cannot lower it, so it is not evaluated. The results
  // equal those of evaluating every pair.
  std::vector<double> bound(P, -1e9), moved(P, 0.0), shape_travel(na, 0.0);
  auto check = [&](double tau) {
    const Eigen::VectorXd q = PathPoint(x, tau);
    for (int j = 0; j < r.dof(); ++j) {
      const double room = std::min(q[j] - r.lower[j], r.upper[j] - q[j]);
      pj[j] = std::min(pj[j], room);
      if (-room > out.max_limit_violation) {
        out.max_limit_violation = -room;
        out.limit_joint = r.joint_names[j];
      }
    }
    for (int p = 0; p < P; ++p) {
      const auto& pr = world_.pairs[p];
      moved[p] += shape_travel[pr[0]] + (pr[1] < na ? shape_travel[pr[1]] : 0.0);
      if (options_.check_skipping && bound[p] - moved[p] > pp[p] + 1e-12) continue;
      double lb;
      const PairDistance d = checker_.Distance(p, pp[p], &lb);
      bound[p] = lb;
      moved[p] = 0.0;
      if (d.capped || d.distance >= pp[p]) continue;
      pp[p] = d.distance;
      if (d.distance < out.min_clearance) {
        out.min_clearance = d.distance;
        out.closest_pair = world_.PairName(p);
        out.closest_phase = tau;
      }
    }
    for (int i = 0; i < na; ++i) last[i] = checker_.shape_pose(i);
  };
  // Largest travel of any point of each arm shape from the last checked pose (m): centre
  // travel plus rotation angle times the shape's bounding radius; returns the largest.
  auto travel = [&]() {
    double m = 0;
    for (int i = 0; i < na; ++i) {
      const Eigen::Isometry3d& X = checker_.shape_pose(i);
      const double angle = Eigen::AngleAxisd(X.linear() * last[i].linear().transpose()).angle();
      shape_travel[i] =
          (X.translation() - last[i].translation()).norm() + angle * r.shapes[i].BoundingRadius();
      m = std::max(m, shape_travel[i]);
    }
    return m;
  };
  checker_.SetConfiguration(PathPoint(x, 0.0));
  check(0.0);
  double tau = 0.0, step = 0.125;
  const double end = T - 1;
  while (tau < end) {
    double next = std::min(end, tau + step);
    checker_.SetConfiguration(PathPoint(x, next));
    double m = travel();
    while (m > spacing && next - tau > 1e-4) {  // too far: halve the step
      step *= 0.5;
      next = std::min(end, tau + step);
      checker_.SetConfiguration(PathPoint(x, next));
      m = travel();
    }
    check(next);
    tau = next;
    if (out.min_clearance < stop_below) break;
    if (m < 0.5 * spacing) step *= 1.5;
  }
  if (per_pair) *per_pair = pp;
  if (per_joint) *per_joint = pj;
  return out;
}

}  // namespace stylecost
