#include "core/collision/safe_pairs.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <mutex>
#include <queue>
#include <utility>

#include "core/collision/collision.h"
#include "core/fnv.h"

namespace stylecost {
namespace {

template <class T>
uint64_t Fold(uint64_t h, const T& v) {
  return Fnv1a(h, &v, sizeof v);
}

// The arm's geometry and the pairs: what the proof depends on.
uint64_t Fingerprint(const CollisionWorld& w, const SafePairOptions& o) {
  uint64_t h = kFnvOffset;
  const RobotModel& r = w.robot;
  for (const Body& b : r.bodies) {
    h = Fnv1a(h, b.pose_in_parent.matrix().data(), 16 * sizeof(double));
    h = Fold(h, b.parent);
    h = Fold(h, b.joint);
    h = Fnv1a(h, b.axis.data(), 3 * sizeof(double));
    h = Fnv1a(h, b.anchor.data(), 3 * sizeof(double));
  }
  h = Fnv1a(h, r.lower.data(), r.lower.size() * sizeof(double));
  h = Fnv1a(h, r.upper.data(), r.upper.size() * sizeof(double));
  for (const Shape& s : r.shapes) {
    h = Fold(h, static_cast<int>(s.type));
    h = Fold(h, s.body);
    h = Fnv1a(h, s.size.data(), 3 * sizeof(double));
    h = Fnv1a(h, s.pose.matrix().data(), 16 * sizeof(double));
  }
  for (const auto& pr : w.pairs) h = Fold(h, pr);
  h = Fold(h, o.clearance);
  h = Fold(h, o.limit_slack);
  h = Fold(h, o.max_joints);
  h = Fold(h, o.max_evaluations);
  return h;
}

bool Provable(const Shape& s) {
  return s.type == Shape::Type::kCapsule || s.type == Shape::Type::kSphere;
}

struct Box {
  std::array<double, 4> lo{}, hi{};
  double distance = 0, bound = 0;                                 // at the centre; over the box
  bool operator<(const Box& o) const { return bound > o.bound; }  // smallest bound on top
};

// Proves pair p of w safe (see the header); checker is on w.
bool ProvePair(const CollisionWorld& w, int p, const SafePairOptions& o,
               CollisionChecker* checker) {
  const RobotModel& r = w.robot;
  const auto& pr = w.pairs[p];
  if (!w.IsArmShape(pr[1])) return false;
  const Shape& sa = w.shape(pr[0]);
  const Shape& sb = w.shape(pr[1]);
  if (!Provable(sa) || !Provable(sb)) return false;
  std::vector<int> ja = r.JointsMoving(sa.body), jb = r.JointsMoving(sb.body);
  const Shape* distal = &sb;
  if (ja.size() > jb.size()) {
    std::swap(ja, jb);
    distal = &sa;
  }
  if (!std::equal(ja.begin(), ja.end(), jb.begin())) return false;  // not on one chain
  const std::vector<int> rel(jb.begin() + ja.size(), jb.end());     // root first
  const int n = static_cast<int>(rel.size());
  if (n > o.max_joints) return false;
  if (n == 0) {  // rigid: one distance
    checker->SetConfiguration(Eigen::VectorXd::Zero(r.dof()));
    return checker->Distance(p).distance > o.clearance;
  }
  std::vector<int> body_of(r.dof(), -1);
  for (int b = 0; b < static_cast<int>(r.bodies.size()); ++b)
    if (r.bodies[b].joint >= 0) body_of[r.bodies[b].joint] = b;
  // Ranges, and a configuration to vary them in (the other joints do not matter).
  Eigen::VectorXd q(r.dof());
  for (int j = 0; j < r.dof(); ++j)
    q[j] = std::isfinite(r.lower[j]) && std::isfinite(r.upper[j]) ? 0.5 * (r.lower[j] + r.upper[j])
                                                                  : 0.0;
  Box root;
  for (int i = 0; i < n; ++i) {
    const int j = rel[i];
    double lo = r.lower[j] - o.limit_slack, hi = r.upper[j] + o.limit_slack;
    if (!(hi - lo < 2 * M_PI)) lo = -M_PI, hi = M_PI;  // a full turn (or unlimited)
    root.lo[i] = lo;
    root.hi[i] = hi;
  }
  // U_i: distances along the chain are fixed, whatever the configuration.
  checker->SetConfiguration(q);
  const KinematicsData& kin = checker->kinematics();
  std::vector<Eigen::Vector3d> anchor(n);
  for (int i = 0; i < n; ++i) {
    const int b = body_of[rel[i]];
    anchor[i] = kin.body_pose(b) * r.bodies[b].anchor;
  }
  const Eigen::Vector3d centre = kin.ShapePose(r, *distal).translation();
  std::array<double, 4> U{};
  double out = (centre - anchor[n - 1]).norm() + distal->BoundingRadius();
  for (int i = n - 1; i >= 0; --i) {
    U[i] = out;
    if (i > 0) out += (anchor[i] - anchor[i - 1]).norm();
  }
  int evaluations = 0;
  auto evaluate = [&](Box* box) {
    double slack = 0;
    for (int i = 0; i < n; ++i) {
      q[rel[i]] = 0.5 * (box->lo[i] + box->hi[i]);
      slack += U[i] * 0.5 * (box->hi[i] - box->lo[i]);
    }
    checker->SetConfiguration(q);
    box->distance = checker->Distance(p).distance;
    box->bound = box->distance - slack;
    ++evaluations;
  };
  std::priority_queue<Box> open;
  evaluate(&root);
  open.push(root);
  while (!open.empty()) {
    const Box box = open.top();
    if (box.bound > o.clearance) return true;  // every open box's bound is at least this
    if (box.distance <= o.clearance) return false;
    if (evaluations + 2 > o.max_evaluations) return false;
    open.pop();
    int split = 0;
    for (int i = 1; i < n; ++i)
      if (U[i] * (box.hi[i] - box.lo[i]) > U[split] * (box.hi[split] - box.lo[split])) split = i;
    const double mid = 0.5 * (box.lo[split] + box.hi[split]);
    Box a = box, b = box;
    a.hi[split] = mid;
    b.lo[split] = mid;
    evaluate(&a);
    evaluate(&b);
    open.push(a);
    open.push(b);
  }
  return false;
}

}  // namespace

std::vector<char> PairsNeverWithin(const CollisionWorld& world, const SafePairOptions& options) {
  static std::mutex mutex;
  static std::map<uint64_t, std::vector<char>> memo;
  const uint64_t key = Fingerprint(world, options);
  {
    std::lock_guard<std::mutex> lock(mutex);
    const auto it = memo.find(key);
    if (it != memo.end()) return it->second;
  }
  CollisionChecker checker(world);
  std::vector<char> safe(world.pairs.size(), 0);
  for (int p = 0; p < static_cast<int>(world.pairs.size()); ++p)
    safe[p] = ProvePair(world, p, options, &checker);
  std::lock_guard<std::mutex> lock(mutex);
  memo[key] = safe;
  return safe;
}

}  // namespace stylecost
