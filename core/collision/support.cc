#include "core/collision/support.h"

#include <algorithm>
#include <cmath>

namespace stylecost {

double Support(const Shape& s, const Eigen::Isometry3d& X, const Eigen::Vector3d& n,
               Eigen::Vector3d* at) {
  const Eigen::Vector3d c = X.translation(), nl = X.linear().transpose() * n;
  Eigen::Vector3d p = Eigen::Vector3d::Zero();  // shape frame
  switch (s.type) {
    case Shape::Type::kSphere:
      p = s.size[0] * nl;
      break;
    case Shape::Type::kCapsule:
      p = Eigen::Vector3d(0, 0, nl.z() >= 0 ? s.size[1] : -s.size[1]) + s.size[0] * nl;
      break;
    case Shape::Type::kCylinder: {
      const double rr = std::hypot(nl.x(), nl.y());
      p = Eigen::Vector3d(rr > 1e-12 ? s.size[0] * nl.x() / rr : s.size[0],
                          rr > 1e-12 ? s.size[0] * nl.y() / rr : 0.0,
                          nl.z() >= 0 ? s.size[1] : -s.size[1]);
      break;
    }
    case Shape::Type::kBox:
      for (int i = 0; i < 3; ++i) p[i] = nl[i] >= 0 ? s.size[i] : -s.size[i];
      break;
    case Shape::Type::kConvex: {
      double best = -1e300;
      for (const Eigen::Vector3d& v : s.hull->vertices)
        if (v.dot(nl) > best) {
          best = v.dot(nl);
          p = v;
        }
      break;
    }
  }
  if (at) *at = X * p;
  return n.dot(c) + nl.dot(p);
}

double Separation(const Shape& a, const Eigen::Isometry3d& Xa, const Shape& b,
                  const Eigen::Isometry3d& Xb, const Eigen::Vector3d& n) {
  return -Support(a, Xa, -n, nullptr) - Support(b, Xb, n, nullptr);
}

double CheapSeparation(const Shape& a, const Eigen::Isometry3d& Xa, const Shape& b,
                       const Eigen::Isometry3d& Xb) {
  double best = -1e300;
  const Eigen::Vector3d c = Xa.translation() - Xb.translation();
  if (c.norm() > 1e-12) best = Separation(a, Xa, b, Xb, c.normalized());
  for (int side = 0; side < 2; ++side) {
    const Shape& s = side == 0 ? a : b;
    if (s.type != Shape::Type::kBox) continue;
    const Eigen::Matrix3d& R = (side == 0 ? Xa : Xb).linear();
    for (int i = 0; i < 3; ++i)
      for (double sign : {1.0, -1.0})
        best = std::max(best, Separation(a, Xa, b, Xb, sign * R.col(i)));
  }
  return best;
}

std::vector<Eigen::Vector3d> SeparatingAxes(const Shape& a, const Eigen::Isometry3d& Xa,
                                            const Shape& b, const Eigen::Isometry3d& Xb) {
  std::vector<Eigen::Vector3d> axes;
  const Eigen::Vector3d c = Xa.translation() - Xb.translation();
  if (c.norm() > 1e-12) axes.push_back(c.normalized());
  for (int side = 0; side < 2; ++side) {
    const Shape& s = side == 0 ? a : b;
    const Eigen::Matrix3d& R = (side == 0 ? Xa : Xb).linear();
    const double sign = side == 0 ? -1.0 : 1.0;
    if (s.type == Shape::Type::kBox) {
      for (int i = 0; i < 3; ++i) {
        axes.push_back(R.col(i));
        axes.push_back(-R.col(i));
      }
    } else if (s.type == Shape::Type::kConvex) {
      for (const Eigen::Vector3d& f : s.hull->normals) axes.push_back(sign * (R * f));
    }
  }
  // Edge against edge (both signs): a hull's edges crossed with the other hull's edges, or with
  // a box's 3 axes or a capsule's or cylinder's axis. Bounded: two large hulls keep the rest.
  auto directions = [](const Shape& s, const Eigen::Isometry3d& X) {
    std::vector<Eigen::Vector3d> d;
    if (s.type == Shape::Type::kConvex) {
      for (const auto& e : s.hull->edges)
        d.push_back(X.linear() * (s.hull->vertices[e[1]] - s.hull->vertices[e[0]]));
    } else if (s.type == Shape::Type::kBox) {
      for (int i = 0; i < 3; ++i) d.push_back(X.linear().col(i));
    } else if (s.type != Shape::Type::kSphere) {
      d.push_back(X.linear().col(2));
    }
    return d;
  };
  const std::vector<Eigen::Vector3d> ea = directions(a, Xa), eb = directions(b, Xb);
  if (ea.size() * eb.size() > 4096) return axes;
  for (const Eigen::Vector3d& u : ea)
    for (const Eigen::Vector3d& v : eb) {
      const Eigen::Vector3d n = u.cross(v);
      const double len = n.norm();
      if (len < 1e-9 * u.norm() * v.norm()) continue;  // parallel edges
      axes.push_back(n / len);
      axes.push_back(-n / len);
    }
  return axes;
}

}  // namespace stylecost
