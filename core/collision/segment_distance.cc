// Closed-form distances from a segment (an arm capsule's core) to segments, boxes and
// cylinders (core/collision/segment_distance.h).
#include "core/collision/segment_distance.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace stylecost {

void CoreSegment(const Shape& s, const Eigen::Isometry3d& X, Eigen::Vector3d* p0,
                 Eigen::Vector3d* d) {
  const double h = s.type == Shape::Type::kCapsule ? s.size[1] : 0.0;
  const Eigen::Vector3d z = X.linear().col(2);
  *p0 = X.translation() - h * z;
  *d = 2 * h * z;
}

double SegmentSegmentClosest(const Eigen::Vector3d& p0, const Eigen::Vector3d& d0,
                             const Eigen::Vector3d& p1, const Eigen::Vector3d& d1, double* s,
                             double* t) {
  // Ericson, Real-Time Collision Detection, 5.1.9: closest points of p0 + s d0 and p1 + t d1,
  // s, t in [0, 1].
  const Eigen::Vector3d r = p0 - p1;
  const double a = d0.squaredNorm(), e = d1.squaredNorm(), f = d1.dot(r);
  constexpr double kEps = 1e-18;
  double sp = 0, tp = 0;
  if (a <= kEps && e <= kEps) {
  } else if (a <= kEps) {
    tp = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d0.dot(r);
    if (e <= kEps) {
      sp = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d0.dot(d1), denom = a * e - b * b;
      sp = denom > kEps * a * e ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      tp = (b * sp + f) / e;
      if (tp < 0) {
        tp = 0;
        sp = std::clamp(-c / a, 0.0, 1.0);
      } else if (tp > 1) {
        tp = 1;
        sp = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  if (s) *s = sp;
  if (t) *t = tp;
  return (r + sp * d0 - tp * d1).norm();
}

double SegmentSegmentDistance(const Eigen::Vector3d& p0, const Eigen::Vector3d& d0,
                              const Eigen::Vector3d& p1, const Eigen::Vector3d& d1) {
  return SegmentSegmentClosest(p0, d0, p1, d1, nullptr, nullptr);
}

double SegmentBoxDistance(const Eigen::Vector3d& a, const Eigen::Vector3d& d,
                          const Eigen::Vector3d& h, double* t_min) {
  // dist^2(t) = sum_i max(|a_i + t d_i| - h_i, 0)^2 is quadratic between the parameters where
  // a coordinate crosses a face plane: minimize it exactly on each such interval.
  double cut[8];
  int nc = 0;
  cut[nc++] = 0.0;
  for (int i = 0; i < 3; ++i) {
    if (d[i] == 0.0) continue;
    for (double side : {-h[i], h[i]}) {
      const double t = (side - a[i]) / d[i];
      if (t > 0.0 && t < 1.0) cut[nc++] = t;
    }
  }
  cut[nc++] = 1.0;
  for (int i = 1; i < nc; ++i)  // insertion sort of at most 8
    for (int j = i; j > 0 && cut[j - 1] > cut[j]; --j) std::swap(cut[j - 1], cut[j]);
  double best = 1e300, best_t = 0;
  for (int k = 0; k + 1 < nc; ++k) {
    const double t0 = cut[k], t1 = cut[k + 1], tm = 0.5 * (t0 + t1);
    double A = 0, B = 0, C = 0;  // A t^2 + B t + C on [t0, t1]
    for (int i = 0; i < 3; ++i) {
      const double x = a[i] + tm * d[i];
      double o;  // offset of the face plane the coordinate is beyond
      if (x > h[i])
        o = a[i] - h[i];
      else if (x < -h[i])
        o = a[i] + h[i];
      else
        continue;
      A += d[i] * d[i];
      B += 2 * o * d[i];
      C += o * o;
    }
    const double t = A > 0 ? std::clamp(-B / (2 * A), t0, t1) : t0;
    const double v = (A * t + B) * t + C;
    if (v < best) {
      best = v;
      best_t = t;
    }
    if (t1 == t0) break;
  }
  if (t_min) *t_min = best_t;
  return std::sqrt(std::max(0.0, best));
}

Eigen::Vector3d CylinderNearest(const Eigen::Vector3d& p, double R, double H) {
  Eigen::Vector3d c(p.x(), p.y(), std::clamp(p.z(), -H, H));
  const double rho = std::hypot(p.x(), p.y());
  if (rho > R) c.head<2>() *= R / rho;
  return c;
}

double SegmentCylinderDistance(const Eigen::Vector3d& a, const Eigen::Vector3d& d, double R,
                               double H, double* t_min) {
  // The distance from a + t d to a convex set is convex in t, so the sign of its slope,
  // (p - nearest(p)) . d, goes from negative to positive once: bisect on it. 0 where the
  // segment enters the cylinder (the minimum is then 0).
  auto slope = [&](double t) {
    const Eigen::Vector3d p = a + t * d;
    return (p - CylinderNearest(p, R, H)).dot(d);
  };
  double t = 0;
  if (d.squaredNorm() > 0 && slope(0.0) < 0) {
    if (slope(1.0) <= 0) {
      t = 1;
    } else {
      double lo = 0, hi = 1;
      for (int it = 0; it < 60 && hi - lo > 1e-13; ++it) {
        const double mid = 0.5 * (lo + hi), g = slope(mid);
        if (g < 0) {
          lo = mid;
        } else if (g > 0) {
          hi = mid;
        } else {
          lo = hi = mid;
        }
      }
      t = 0.5 * (lo + hi);
    }
  }
  if (t_min) *t_min = t;
  const Eigen::Vector3d p = a + t * d;
  return (p - CylinderNearest(p, R, H)).norm();
}

}  // namespace stylecost
