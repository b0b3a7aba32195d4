#include "core/interpolation.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace stylecost {
namespace {

// Adds w * x[i] to the weights, merging repeated indices.
void Add(SplineWeights* sw, int T, int i, double w) {
  for (int k = 0; k < 4; ++k)
    if (sw->index[k] == i) sw->weight[k] += w;
}

// Tangent m[t] as (index, coefficient) pairs: m[t] = 0.5 x[t+1] - 0.5 x[t-1], zero at the ends.
void AddTangent(SplineWeights* sw, int T, int t, double c) {
  if (t <= 0 || t >= T - 1) return;
  Add(sw, T, t + 1, 0.5 * c);
  Add(sw, T, t - 1, -0.5 * c);
}

SplineWeights Combine(int T, int s, double h00, double h10, double h01, double h11) {
  if (T < 2 || s < 0 || s > T - 2) throw std::out_of_range("PathWeights: segment out of range");
  SplineWeights sw;
  // Fixed layout: the existing waypoints among s-1..s+2, in order, whatever the weights.
  int k = 0;
  for (int i = s - 1; i <= s + 2; ++i)
    if (i >= 0 && i < T) sw.index[k++] = i;
  Add(&sw, T, s, h00);
  Add(&sw, T, s + 1, h01);
  AddTangent(&sw, T, s, h10);
  AddTangent(&sw, T, s + 1, h11);
  return sw;
}

}  // namespace

SplineWeights PathWeights(int T, int s, double a) {
  const double a2 = a * a, a3 = a2 * a;
  return Combine(T, s, 2 * a3 - 3 * a2 + 1, a3 - 2 * a2 + a, -2 * a3 + 3 * a2, a3 - a2);
}

SplineWeights PathVelocityWeights(int T, int s, double a) {
  const double a2 = a * a;
  return Combine(T, s, 6 * a2 - 6 * a, 3 * a2 - 4 * a + 1, -6 * a2 + 6 * a, 3 * a2 - 2 * a);
}

SplineWeights PathAccelerationWeights(int T, int s, double a) {
  return Combine(T, s, 12 * a - 6, 6 * a - 4, -12 * a + 6, 6 * a - 2);
}

Eigen::VectorXd PathPoint(const Eigen::Ref<const Eigen::MatrixXd>& x, double tau) {
  const int T = static_cast<int>(x.cols());
  tau = std::clamp(tau, 0.0, static_cast<double>(T - 1));
  const int s = std::min(static_cast<int>(std::floor(tau)), T - 2);
  const SplineWeights w = PathWeights(T, s, tau - s);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(x.rows());
  for (int k = 0; k < 4; ++k)
    if (w.index[k] >= 0) q += w.weight[k] * x.col(w.index[k]);
  return q;
}

void PathAtTime(const Eigen::Ref<const Eigen::MatrixXd>& x, double duration, double t,
                PathState* out) {
  const int T = static_cast<int>(x.cols());
  const double h = duration / (T - 1);  // segment duration, s
  out->q.setZero(x.rows());
  out->qd.setZero(x.rows());
  out->qdd.setZero(x.rows());
  const bool outside = t <= 0 || t >= duration;
  const double tau = std::clamp(t / h, 0.0, static_cast<double>(T - 1));
  const int s = std::min(static_cast<int>(std::floor(tau)), T - 2);
  const double a = tau - s;
  const SplineWeights w = PathWeights(T, s, a);
  for (int k = 0; k < 4; ++k)
    if (w.index[k] >= 0) out->q += w.weight[k] * x.col(w.index[k]);
  if (outside) return;
  const SplineWeights v = PathVelocityWeights(T, s, a);
  const SplineWeights acc = PathAccelerationWeights(T, s, a);
  for (int k = 0; k < 4; ++k) {
    if (v.index[k] >= 0) out->qd += (v.weight[k] / h) * x.col(v.index[k]);
    if (acc.index[k] >= 0) out->qdd += (acc.weight[k] / (h * h)) * x.col(acc.index[k]);
  }
}

PathState PathAtTime(const Eigen::Ref<const Eigen::MatrixXd>& x, double duration, double t) {
  PathState out;
  PathAtTime(x, duration, t, &out);
  return out;
}

}  // namespace stylecost
