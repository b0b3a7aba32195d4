#include "core/collision/collision.h"

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "core/collision/support.h"

namespace stylecost {

struct CollisionChecker::Impl {
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> objects;
  fcl::DistanceRequestd request;
};

namespace {

// Arm shapes are capsules and spheres: FCL gets their core (a segment or a point) and the radius
// is subtracted afterwards, which is exact for signed distance of a Minkowski sum with a ball
// and keeps FCL's EPA (which asserts on some penetrating pairs) out of the loop.
std::shared_ptr<fcl::CollisionGeometryd> MakeGeometry(const Shape& s, bool core) {
  if (core) {
    if (s.type == Shape::Type::kSphere) return std::make_shared<fcl::Sphered>(1e-9);
    return std::make_shared<fcl::Capsuled>(1e-9, 2 * s.size[1]);
  }
  switch (s.type) {
    case Shape::Type::kSphere:
      return std::make_shared<fcl::Sphered>(s.size[0]);
    case Shape::Type::kCapsule:
      return std::make_shared<fcl::Capsuled>(s.size[0], 2 * s.size[1]);
    case Shape::Type::kCylinder:
      return std::make_shared<fcl::Cylinderd>(s.size[0], 2 * s.size[1]);
    case Shape::Type::kBox:
      return std::make_shared<fcl::Boxd>(2 * s.size[0], 2 * s.size[1], 2 * s.size[2]);
    case Shape::Type::kConvex: {
      auto v = std::make_shared<std::vector<Eigen::Vector3d>>(s.hull->vertices);
      auto f = std::make_shared<std::vector<int>>();
      for (const auto& t : s.hull->faces) f->insert(f->end(), {3, t[0], t[1], t[2]});
      return std::make_shared<fcl::Convexd>(v, static_cast<int>(s.hull->faces.size()), f);
    }
  }
  throw std::logic_error("unknown shape type");
}

// Signed distance from a world point to an obstacle shape and the gradient direction (unit,
// world). Used only when an arm shape's core is inside the obstacle.
double PointSignedDistance(const Eigen::Vector3d& p, const Shape& s, const Eigen::Isometry3d& X,
                           Eigen::Vector3d* n) {
  const Eigen::Vector3d l = X.linear().transpose() * (p - X.translation());
  Eigen::Vector3d nl = Eigen::Vector3d::UnitZ();
  double d = 0;
  switch (s.type) {
    case Shape::Type::kSphere:
      d = l.norm() - s.size[0];
      if (l.norm() > 1e-12) nl = l.normalized();
      break;
    case Shape::Type::kCapsule: {
      const double z = std::clamp(l.z(), -s.size[1], s.size[1]);
      const Eigen::Vector3d v = l - Eigen::Vector3d(0, 0, z);
      d = v.norm() - s.size[0];
      if (v.norm() > 1e-12) nl = v.normalized();
      break;
    }
    case Shape::Type::kCylinder: {
      const double rr = std::hypot(l.x(), l.y());
      const double dr = rr - s.size[0], dz = std::abs(l.z()) - s.size[1];
      if (dr > dz) {
        d = dr;
        nl = rr > 1e-12 ? Eigen::Vector3d(l.x() / rr, l.y() / rr, 0) : Eigen::Vector3d::UnitX();
      } else {
        d = dz;
        nl = Eigen::Vector3d(0, 0, l.z() >= 0 ? 1 : -1);
      }
      break;
    }
    case Shape::Type::kBox: {
      Eigen::Index i;
      d = (l.cwiseAbs() - s.size).maxCoeff(&i);
      nl.setZero();
      nl[i] = l[i] >= 0 ? 1 : -1;
      break;
    }
    case Shape::Type::kConvex:
      d = s.hull->PlaneDistance(l, &nl);
      break;
  }
  *n = X.linear() * nl;
  return d;
}

// Distance from point p to an oriented box (half-extents h, pose X); 0 inside.
double PointBoxDistance(const Eigen::Vector3d& p, const Eigen::Isometry3d& X,
                        const Eigen::Vector3d& h) {
  const Eigen::Vector3d local = X.linear().transpose() * (p - X.translation());
  const Eigen::Vector3d out = (local.cwiseAbs() - h).cwiseMax(0.0);
  return out.norm();
}

}  // namespace

CollisionChecker::CollisionChecker(const CollisionWorld& world)
    : world_(world), impl_(std::make_unique<Impl>()) {
  const int n = world.num_shapes();
  shape_pose_.resize(n);
  for (int i = 0; i < n; ++i) {
    const Shape& s = world.shape(i);
    const bool arm = world.IsArmShape(i);
    if (arm && s.type != Shape::Type::kSphere && s.type != Shape::Type::kCapsule &&
        s.type != Shape::Type::kConvex)
      throw std::invalid_argument("arm shape " + s.name + ": must be a capsule, sphere or convex");
    if (s.type == Shape::Type::kConvex && !s.hull)
      throw std::invalid_argument("convex shape " + s.name + " has no hull");
    // Arm capsules and spheres are measured by their cores; hulls whole.
    impl_->objects.push_back(std::make_unique<fcl::CollisionObjectd>(
        MakeGeometry(s, arm && s.type != Shape::Type::kConvex)));
    if (!world.IsArmShape(i)) {
      shape_pose_[i] = s.pose;
      impl_->objects.back()->setTransform(s.pose);
    }
  }
  // Plain distance (GJK) between cores; no EPA: both of FCL's GJK solvers abort on some
  // penetrating pairs in Debian's build.
  impl_->request.enable_nearest_points = true;
  impl_->request.enable_signed_distance = false;
  impl_->request.gjk_solver_type = fcl::GST_LIBCCD;
  impl_->request.distance_tolerance = 1e-8;
  Ja_.resize(3, world.robot.dof());
  Jb_.resize(3, world.robot.dof());
}

CollisionChecker::~CollisionChecker() = default;

void CollisionChecker::SetConfiguration(const Eigen::Ref<const Eigen::VectorXd>& q) {
  kin_.Compute(world_.robot, q);
  const int na = static_cast<int>(world_.robot.shapes.size());
  for (int i = 0; i < na; ++i) {
    shape_pose_[i] = kin_.ShapePose(world_.robot, world_.robot.shapes[i]);
    impl_->objects[i]->setTransform(shape_pose_[i]);
  }
}

double CollisionChecker::LowerBound(int p, double cap) const {
  const auto& pr = world_.pairs[p];
  const Shape& a = world_.shape(pr[0]);
  const Shape& b = world_.shape(pr[1]);
  const Eigen::Isometry3d& Xa = shape_pose_[pr[0]];
  const Eigen::Isometry3d& Xb = shape_pose_[pr[1]];
  const Eigen::Vector3d ca = Xa.translation();
  // Bounding spheres first (box: the box itself against a's sphere). Valid only while they do
  // not overlap: a penetrating core's depth can go below it.
  const double sphere =
      b.type == Shape::Type::kBox
          ? PointBoxDistance(ca, Xb, b.size) - a.BoundingRadius()
          : (ca - Xb.translation()).norm() - a.BoundingRadius() - b.BoundingRadius();
  if (sphere >= 0 && sphere >= cap) return sphere;
  if (a.type == Shape::Type::kConvex || b.type == Shape::Type::kConvex) {
    // Separation along the centres' direction and a box's axes: a lower bound apart or
    // penetrating. The same slack as below for GJK's error.
    double sep = CheapSeparation(a, Xa, b, Xb);
    sep -= 1e-3 * std::abs(sep) + 2e-7;
    return sphere >= 0 ? std::max(sphere, sep) : sep;
  }
  // a's core: a segment (capsule) or a point (sphere), world frame, against b.
  Eigen::Vector3d a0, da;
  CoreSegment(a, Xa, &a0, &da);
  double core = 0;
  switch (b.type) {
    case Shape::Type::kBox: {  // exact outside
      const Eigen::Matrix3d Rt = Xb.linear().transpose();
      core = SegmentBoxDistance(Rt * (a0 - Xb.translation()), Rt * da, b.size);
      // The core touches or enters the box: Distance's depth (the deepest of points along the
      // core) is at least minus the smallest half-extent.
      if (core <= 0) return -b.size.minCoeff() - a.size[0] - 2e-7;
      break;
    }
    case Shape::Type::kSphere:  // exact; below the depth of any core point inside
      core = SegmentSegmentDistance(a0, da, Xb.translation(), Eigen::Vector3d::Zero()) - b.size[0];
      break;
    case Shape::Type::kCapsule:     // the same
    case Shape::Type::kCylinder: {  // the capsule about the cylinder's axis contains it
      const Eigen::Vector3d zb = Xb.linear().col(2);
      core = SegmentSegmentDistance(a0, da, Xb.translation() - b.size[1] * zb, 2 * b.size[1] * zb) -
             b.size[0];
      break;
    }
    case Shape::Type::kConvex:  // handled above
      break;
  }
  // libccd's GJK comes out up to ~1.3e-4 (relative) below the exact distance (measured on
  // random capsule-box pairs), and Distance treats cores within 1e-7 m as touching: with this
  // slack a pair the bound caps is one FCL would report at or above the cap too, so results
  // equal those of calling FCL for every pair.
  const double lb = core - 1e-3 * std::abs(core) - 2e-7 - a.size[0];
  return sphere >= 0 ? std::max(sphere, lb) : lb;
}

bool CollisionChecker::CoreDistance(int p, double* core, Eigen::Vector3d* ca,
                                    Eigen::Vector3d* cb) const {
  const auto& pr = world_.pairs[p];
  const Shape& a = world_.shape(pr[0]);
  const Shape& b = world_.shape(pr[1]);
  if (a.type == Shape::Type::kConvex || b.type == Shape::Type::kConvex) return false;
  const Eigen::Isometry3d& Xa = shape_pose_[pr[0]];
  const Eigen::Isometry3d& Xb = shape_pose_[pr[1]];
  const bool b_arm = world_.IsArmShape(pr[1]);
  // a's core: the segment a0 + s da (a point for a sphere), world frame.
  Eigen::Vector3d a0, da;
  CoreSegment(a, Xa, &a0, &da);
  switch (b.type) {
    case Shape::Type::kSphere:
    case Shape::Type::kCapsule: {
      // b's core; an obstacle's radius is part of it (FCL measures obstacles whole).
      Eigen::Vector3d b0, db;
      CoreSegment(b, Xb, &b0, &db);
      double s, t;
      const double dist = SegmentSegmentClosest(a0, da, b0, db, &s, &t);
      *ca = a0 + s * da;
      *cb = b0 + t * db;
      *core = dist;
      if (!b_arm) {
        *core -= b.size[0];
        if (dist > 0) *cb += (b.size[0] / dist) * (*ca - *cb);
      }
      return true;
    }
    case Shape::Type::kBox:
    case Shape::Type::kCylinder: {
      if (b_arm) return false;  // arm shapes are capsules, spheres or hulls
      const Eigen::Matrix3d Rt = Xb.linear().transpose();
      const Eigen::Vector3d la = Rt * (a0 - Xb.translation()), ld = Rt * da;
      double t;
      Eigen::Vector3d near;  // b's nearest point, b's frame
      if (b.type == Shape::Type::kBox) {
        *core = SegmentBoxDistance(la, ld, b.size, &t);
        near = (la + t * ld).cwiseMax(-b.size).cwiseMin(b.size);
      } else {
        *core = SegmentCylinderDistance(la, ld, b.size[0], b.size[1], &t);
        near = CylinderNearest(la + t * ld, b.size[0], b.size[1]);
      }
      *ca = a0 + t * da;
      *cb = Xb * near;
      return true;
    }
    case Shape::Type::kConvex:
      break;
  }
  return false;
}

PairDistance CollisionChecker::Distance(int p, double cap, double* lower_bound) {
  PairDistance out;
  const double lb = LowerBound(p, cap);
  if (lb >= cap) {
    out.distance = cap;
    out.capped = true;
    if (lower_bound) *lower_bound = lb;
    return out;
  }
  const auto& pr = world_.pairs[p];
  const Shape& sa = world_.shape(pr[0]);
  const Shape& sb = world_.shape(pr[1]);
  const bool b_arm = world_.IsArmShape(pr[1]);
  const double ra = sa.CoreRadius(), rb = b_arm ? sb.CoreRadius() : 0.0;
  ++narrow_queries_;
  Eigen::Vector3d ca, cb;
  double core;
  if (!closed_form_ || !CoreDistance(p, &core, &ca, &cb)) {
    ++fcl_queries_;
    fcl::DistanceResultd res;
    fcl::distance(impl_->objects[pr[0]].get(), impl_->objects[pr[1]].get(), impl_->request, res);
    ca = res.nearest_points[0];
    cb = res.nearest_points[1];
    core = res.min_distance;
  }
  Eigen::Vector3d n = Eigen::Vector3d::UnitZ();
  const bool hull = sa.type == Shape::Type::kConvex || sb.type == Shape::Type::kConvex;
  bool apart = core > 1e-7;
  if (apart) n = (ca - cb) / (ca - cb).norm();
  if (apart && hull) {
    // libccd's GJK on a hull now and then reports penetrating shapes as apart (measured: a
    // hexagonal prism against a sphere's centre at +14.7 mm where the exact distance is -6.5
    // mm; FCL issue #366). A true distance equals the separation along its own normal: check.
    const double sep = Separation(sa, shape_pose_[pr[0]], sb, shape_pose_[pr[1]], n);
    apart = sep >= core - ra - rb - 1e-6 - 1e-3 * std::abs(core);
  }
  if (apart) {
  } else if (hull) {
    // A hull touches or enters the other shape (or GJK failed): the largest separation over the
    // separating-axis candidates, never above the signed distance (exact for two polytopes up
    // to edge-edge axes). Its witnesses are the support points of each shape along the axis.
    const Eigen::Isometry3d &Xa = shape_pose_[pr[0]], &Xb = shape_pose_[pr[1]];
    double best = -1e300;
    for (const Eigen::Vector3d& ax : SeparatingAxes(sa, Xa, sb, Xb)) {
      const double sep = Separation(sa, Xa, sb, Xb, ax);
      if (sep > best) {
        best = sep;
        n = ax;
      }
    }
    out.distance = best;
    out.normal = n;
    Support(sa, Xa, -n, &out.point_a);
    Support(sb, Xb, n, &out.point_b);
    if (lower_bound) *lower_bound = out.distance;
    return out;
  } else if (!b_arm) {
    // The core touches or enters the obstacle: deepest of a few points along the core.
    const Eigen::Isometry3d& Xa = shape_pose_[pr[0]];
    const int m = sa.type == Shape::Type::kCapsule ? 5 : 1;
    core = 1e9;
    for (int i = 0; i < m; ++i) {
      const double z = m == 1 ? 0.0 : sa.size[1] * (2.0 * i / (m - 1) - 1.0);
      const Eigen::Vector3d pt = Xa * Eigen::Vector3d(0, 0, z);
      Eigen::Vector3d ni;
      const double di = PointSignedDistance(pt, sb, shape_pose_[pr[1]], &ni);
      if (di < core) {
        core = di;
        ca = pt;
        n = ni;
      }
    }
    cb = ca - core * n;
  } else {
    // Two arm cores cross: push the centres apart.
    const Eigen::Vector3d c = shape_pose_[pr[0]].translation() - shape_pose_[pr[1]].translation();
    n = c.norm() > 1e-12 ? Eigen::Vector3d(c.normalized()) : Eigen::Vector3d::UnitZ();
    core = 0.0;
  }
  out.distance = core - ra - rb;
  out.normal = n;
  out.point_a = ca - ra * n;
  out.point_b = cb + rb * n;
  if (lower_bound) *lower_bound = out.distance;
  return out;
}

void CollisionChecker::DistanceGradient(int p, const PairDistance& d,
                                        Eigen::Ref<Eigen::VectorXd> grad) {
  grad.setZero();
  if (d.capped) return;
  const auto& pr = world_.pairs[p];
  const RobotModel& r = world_.robot;
  kin_.PointJacobian(r, world_.shape(pr[0]).body, d.point_a, Ja_);
  grad = Ja_.transpose() * d.normal;
  if (world_.IsArmShape(pr[1])) {
    kin_.PointJacobian(r, world_.shape(pr[1]).body, d.point_b, Jb_);
    grad -= Jb_.transpose() * d.normal;
  }
}

double CollisionChecker::MinDistance(int* pair, double cap) {
  double best = cap;
  int arg = -1;
  for (int p = 0; p < static_cast<int>(world_.pairs.size()); ++p) {
    const PairDistance d = Distance(p, best);
    if (!d.capped && d.distance < best) {
      best = d.distance;
      arg = p;
    }
  }
  if (pair) *pair = arg;
  return best;
}

std::vector<std::string> CollisionChecker::PairsCloserThan(double threshold) {
  std::vector<std::string> out;
  for (int p = 0; p < static_cast<int>(world_.pairs.size()); ++p) {
    const PairDistance d = Distance(p, threshold);
    if (!d.capped && d.distance < threshold) {
      char buf[64];
      std::snprintf(buf, sizeof buf, " (%.3f m)", d.distance);
      const Shape& a = world_.shape(world_.pairs[p][0]);
      const Shape& b = world_.shape(world_.pairs[p][1]);
      auto who = [](const Shape& s) {
        return s.body_name.empty() ? s.name : s.name + " of body " + s.body_name;
      };
      out.push_back(who(a) + " / " + who(b) + buf);
    }
  }
  return out;
}

}  // namespace stylecost
