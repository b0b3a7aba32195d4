// The hand's speed profile between the waypoints, shared by the neural cost's motion inputs
// (core/motion_context.h) and the trajectory-level descriptors (core/motion_descriptors.h).
//
// Execution tracks the Catmull-Rom spline through the waypoints (core/interpolation.h); the
// profile reads the same spline through the hand's positions p (tangents m_t = (p[t+1] -
// p[t-1]) / 2, zero at both ends), sampled kProfileSamples times per segment, so that a pause or
// a surge between waypoints is seen (the joints' spline mapped through forward kinematics is
// close to it: on 1,504 executed held-out motions, the pause fractions it gives correlate 0.998
// with the executed ones). Speeds are per segment (m / segment): u = sqrt(||v||^2 + eps^2) - eps,
// eps = 3e-3; the peak is the p-norm (sum u^16 + delta^16)^(1/16), delta = 1e-4 (smooth at two
// equal peaks, between max u and 1.3 max u); r = u / peak. The spline's jerk is constant per
// segment: 12 p_s + 6 m_s - 12 p_{s+1} + 6 m_{s+1} (m / segment^3).
#pragma once

#include <Eigen/Core>
#include <vector>

namespace stylecost {

constexpr int kProfileSamples = 8;  // per segment

struct HandProfile {
  int T = 0, n = 0;       // waypoints; samples ((T - 1) kProfileSamples + 1, the last at rest)
  Eigen::Matrix3Xd m;     // tangents (3 x T)
  Eigen::Matrix3Xd v;     // sample velocities (3 x n), m / segment
  Eigen::VectorXd u, r;   // speeds and their ratio to the peak (n)
  double peak = 0;        // m / segment
  Eigen::Matrix3Xd jerk;  // per segment (3 x (T - 1)), m / segment^3
  std::vector<bool> mid;  // samples in the middle 80% of the time
  int n_mid = 0;
};
HandProfile MakeHandProfile(const Eigen::Matrix3Xd& p);

// Adds to gp (3 x T) d/dp of a function whose derivatives are gr (n, by r), gpeak (by the peak)
// and gjerk (3 x (T - 1), by each segment's jerk), exact.
void HandProfileBackward(const HandProfile& f, const Eigen::Ref<const Eigen::VectorXd>& gr,
                         double gpeak, const Eigen::Ref<const Eigen::Matrix3Xd>& gjerk,
                         Eigen::Matrix3Xd* gp);

// d r_i / d p_s and d r_i / d p_{s+1} (1 x 3 each) of sample i of segment s with the peak held
// fixed and the tangents' other waypoints left out (for block-tridiagonal Gauss-Newton).
void LocalRatioJacobian(const HandProfile& f, int i, Eigen::RowVector3d* d0,
                        Eigen::RowVector3d* d1);
// The same for segment s's jerk: d jerk_s / d p_s = a0 I, d jerk_s / d p_{s+1} = a1 I.
void LocalJerkJacobian(const HandProfile& f, int s, double* a0, double* a1);

}  // namespace stylecost
