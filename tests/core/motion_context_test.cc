// core/motion_context and core/motion_descriptors: the whole-motion inputs of the neural cost and
// the trajectory-level descriptors, their exact (dense) derivatives against finite differences
// (the shared helper) at random motions, at a motion with a pause and at one with two equal speed
// peaks, and the neural cost's frozen-context Gauss-Newton Hessian (PSD, banded).
#include "core/motion_context.h"

#include <Eigen/Eigenvalues>
#include <catch2/catch.hpp>

#include "core/gradient_check.h"
#include "core/motion_descriptors.h"
#include "core/neural_cost.h"
#include "tests/core/core_test_util.h"
#include "tests/core/style_test_util.h"

using namespace stylecost;

namespace {

// States whose hand moves along x with the given step lengths (m), joints likewise, pointing
// tilted by the step index.
WaypointStates LineStates(const std::vector<double>& steps) {
  const int T = static_cast<int>(steps.size()) + 1;
  WaypointStates s;
  s.q = Eigen::MatrixXd::Zero(7, T);
  s.position = Eigen::Matrix3Xd::Zero(3, T);
  s.direction = Eigen::Matrix3Xd::Zero(3, T);
  for (int t = 0; t < T; ++t) {
    if (t > 0) {
      s.position.col(t) =
          s.position.col(t - 1) + Eigen::Vector3d(steps[t - 1], 0, 0.1 * steps[t - 1]);
      s.q.col(t) = s.q.col(t - 1) + Eigen::VectorXd::Constant(7, steps[t - 1]);
    }
    s.direction.col(t) = Eigen::Vector3d(std::sin(0.1 * t), 0, std::cos(0.1 * t));
  }
  return s;
}

// positions (3 T) then joints (7 T) then directions (3 T), flattened column-major.
Eigen::VectorXd Flatten(const WaypointStates& s) {
  const int T = s.T();
  Eigen::VectorXd v(13 * T);
  v << Eigen::Map<const Eigen::VectorXd>(s.position.data(), 3 * T),
      Eigen::Map<const Eigen::VectorXd>(s.q.data(), 7 * T),
      Eigen::Map<const Eigen::VectorXd>(s.direction.data(), 3 * T);
  return v;
}
WaypointStates Unflatten(const Eigen::VectorXd& v, int T) {
  WaypointStates s;
  s.position = Eigen::Map<const Eigen::Matrix3Xd>(v.data(), 3, T);
  s.q = Eigen::Map<const Eigen::MatrixXd>(v.data() + 3 * T, 7, T);
  s.direction = Eigen::Map<const Eigen::Matrix3Xd>(v.data() + 10 * T, 3, T);
  return s;
}

// Jacobian check of the context values (8 T) against the backward pass, row by row.
GradientCheck CheckContext(const WaypointStates& s0) {
  const int T = s0.T();
  VectorFunction f = [T](const Eigen::VectorXd& v, Eigen::MatrixXd* J) {
    const WaypointStates s = Unflatten(v, T);
    const MotionContext c = ComputeMotionContext(s);
    if (J) {
      J->setZero(kMotionContextSize * T, v.size());
      for (int r = 0; r < kMotionContextSize * T; ++r) {
        Eigen::MatrixXd G = Eigen::MatrixXd::Zero(kMotionContextSize, T);
        G.data()[r] = 1;
        Eigen::Matrix3Xd dp = Eigen::Matrix3Xd::Zero(3, T);
        Eigen::MatrixXd dq = Eigen::MatrixXd::Zero(7, T);
        MotionContextBackward(c, G, &dp, &dq);
        J->row(r).head(3 * T) = Eigen::Map<const Eigen::VectorXd>(dp.data(), 3 * T);
        J->row(r).segment(3 * T, 7 * T) = Eigen::Map<const Eigen::VectorXd>(dq.data(), 7 * T);
      }
    }
    return Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(c.values.data(), c.values.size()));
  };
  return CheckJacobian(f, Flatten(s0));
}

GradientCheck CheckDescriptors(const WaypointStates& s0) {
  const int T = s0.T();
  VectorFunction f = [T](const Eigen::VectorXd& v, Eigen::MatrixXd* J) {
    const WaypointStates s = Unflatten(v, T);
    if (J) {
      J->setZero(kNumMotionDescriptors, v.size());
      for (int k = 0; k < kNumMotionDescriptors; ++k) {
        Eigen::Matrix3Xd dp = Eigen::Matrix3Xd::Zero(3, T), dd = Eigen::Matrix3Xd::Zero(3, T);
        MotionDescriptorsBackward(s, Eigen::VectorXd::Unit(kNumMotionDescriptors, k), &dp, &dd);
        J->row(k).head(3 * T) = Eigen::Map<const Eigen::VectorXd>(dp.data(), 3 * T);
        J->row(k).tail(3 * T) = Eigen::Map<const Eigen::VectorXd>(dd.data(), 3 * T);
      }
    }
    return MotionDescriptors(s);
  };
  // A short step: the surge terms' sigmoids (width 0.02) are steep where every step is equal.
  return CheckJacobian(f, Flatten(s0), 1e-7);
}

}  // namespace

TEST_CASE("Motion context: values at a pause and at two equal peaks") {
  // Steps (m): two equal surges around a pause (waypoints 3, 4 and 5 equal), mirror-symmetric.
  const WaypointStates s = LineStates({0.05, 0.2, 0.1, 0, 0, 0.1, 0.2, 0.05});
  const MotionContext c = ComputeMotionContext(s);
  // The smooth peak lies between the fastest sample and 1.31 times it (73 samples, p = 16).
  const double top = c.profile.u.maxCoeff();
  CHECK(c.profile.peak >= top);
  CHECK(c.profile.peak < 1.31 * top);
  // Both surges get the same ratio (segment 1 mirrors segment 6); at waypoint 4 the spline
  // stands still; the path done ends at 1 and does not move during the pause.
  CHECK(c.values(4, 2) == Approx(c.values(4, 7)).epsilon(1e-9));
  CHECK(c.values(4, 2) > 0.5);
  CHECK(c.values(2, 5) == Approx(0).margin(1e-3));
  CHECK(c.values(6, 8) == Approx(1).epsilon(1e-3));
  CHECK(c.values(6, 5) == Approx(c.values(6, 4)));
  CHECK(c.values.col(0).isZero());
  CHECK(c.values(7, 4) > 0.1);  // the spline jerks into the pause (6 m_3 = 0.3 m / segment^3)
  // Scale-free: the same motion twice as large has the same ratios (up to the smoothing).
  const MotionContext c2 = ComputeMotionContext(LineStates({0.1, 0.4, 0.2, 0, 0, 0.2, 0.4, 0.1}));
  CHECK((c2.values.middleRows(2, 5) - c.values.middleRows(2, 5)).cwiseAbs().maxCoeff() < 0.02);
}

TEST_CASE("Motion context and descriptors: exact derivatives at a pause, two equal peaks, random") {
  std::vector<WaypointStates> cases{
      LineStates({0.05, 0.2, 0.1, 0, 0, 0.1, 0.2, 0.05}),  // pause and two equal peaks
      LineStates({0.1, 0.1, 0.1, 0.1}),                    // every step equal
  };
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0, 0.1);
  for (int k = 0; k < 2; ++k) {
    WaypointStates s = LineStates({0.1, 0.05, 0.2, 0.1, 0.02, 0.1, 0.3});
    for (int i = 0; i < s.position.size(); ++i) s.position.data()[i] += n(rng);
    for (int i = 0; i < s.q.size(); ++i) s.q.data()[i] += n(rng);
    cases.push_back(s);
  }
  for (size_t i = 0; i < cases.size(); ++i) {
    INFO("case " << i);
    const GradientCheck gc = CheckContext(cases[i]);
    INFO("context: " << gc.Describe());
    CHECK(gc.Passed(1e-5));
    const GradientCheck gd = CheckDescriptors(cases[i]);
    INFO("descriptors: " << gd.Describe());
    CHECK(gd.Passed(1e-5));
  }
}

TEST_CASE("Motion descriptors: a pause and surges show") {
  const WaypointStates smooth = LineStates({0.02, 0.06, 0.1, 0.12, 0.12, 0.1, 0.06, 0.02});
  const WaypointStates paused = LineStates({0.04, 0.12, 0.12, 0.0, 0.0, 0.12, 0.12, 0.04});
  const Eigen::VectorXd a = MotionDescriptors(smooth), b = MotionDescriptors(paused);
  CHECK(b[0] > a[0] + 0.1);                     // more time below 10% of the peak
  CHECK(b[6] > a[6] + 0.5);                     // a second surge through half the peak
  CHECK(a[6] == Approx(1).margin(0.2));         // one surge (smoothed: sigmoid width 0.06)
  CHECK(a[11] == Approx(b[11]).margin(1e-12));  // the same pointing: the same pointing_up
}

TEST_CASE("Neural cost with motion inputs: exact gradient, frozen-context Gauss-Newton PSD") {
  const auto robot = test::Robot();
  std::mt19937_64 rng(5);
  for (int context : {2, 3}) {
    const int n = NeuralInputSize(7, context, true);
    REQUIRE(n == context * 7 + 7 + kMotionContextSize);
    Mlp net({n, 42, 21, 21}, 6);
    const Eigen::VectorXd mean = test::UniformVector(n, 8) * 0.1;
    const Eigen::VectorXd scale = Eigen::VectorXd::Constant(n, 0.5);
    const NeuralCost cost(robot, net, mean, scale, 1.0, true);
    REQUIRE(cost.motion());
    REQUIRE(cost.context() == context);
    for (int T : {3, 10}) {
      std::vector<Eigen::MatrixXd> xs{test::RandomTrajectory(*robot, T, &rng)};
      Eigen::MatrixXd paused = test::RandomTrajectory(*robot, T, &rng);
      paused.col(T / 2) = paused.col(T / 2 - 1);  // a pause: two equal waypoints
      xs.push_back(paused);
      for (const Eigen::MatrixXd& x : xs) {
        const GradientCheck g = CheckCostGradient(cost, x);
        INFO("context " << context << ", T " << T << ": " << g.Describe());
        CHECK(g.Passed(1e-6));
        CHECK(cost.Eval(x, nullptr) == Approx(cost.Value(KinematicStates(*robot, x))));
        BlockTridiagonal H(7, T);
        cost.AddHessian(x, 1.0, &H);
        const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(H.ToDense());
        CHECK(es.eigenvalues().minCoeff() > -1e-9 * es.eigenvalues().maxCoeff());
        CHECK(es.eigenvalues().maxCoeff() > 0);
        // The planner's dense Hessian: the PSD part of the differenced one, so at least the
        // raw one in every direction.
        REQUIRE(cost.HasDenseHessian());
        Eigen::MatrixXd Hd = Eigen::MatrixXd::Zero(7 * T, 7 * T);
        cost.AddDenseHessian(x, 1.0, &Hd);
        const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> ed(Hd);
        CHECK(ed.eigenvalues().minCoeff() > -1e-9 * ed.eigenvalues().maxCoeff());
        const Eigen::VectorXd d = test::UniformVector(7 * T, 30 + T);
        const double h = 1e-4;
        const Eigen::MatrixXd dx = d.reshaped(7, T);
        const double curv = (cost.Eval(x + h * dx, nullptr) - 2 * cost.Eval(x, nullptr) +
                             cost.Eval(x - h * dx, nullptr)) /
                            (h * h);
        CHECK(d.dot(Hd * d) >= curv - 1e-3 * (1 + std::abs(curv)));
      }
    }
  }
  CHECK_FALSE(NeuralCost(robot, Mlp({21, 4, 3}, 1), Eigen::VectorXd::Zero(21),
                         Eigen::VectorXd::Ones(21))
                  .HasDenseHessian());  // the paper's inputs keep the banded Gauss-Newton
  // A network for the paper's inputs is refused for motion inputs, naming both sizes.
  CHECK_THROWS_WITH(NeuralCost(robot, Mlp({21, 4, 3}, 1), Eigen::VectorXd::Zero(21),
                               Eigen::VectorXd::Ones(21), 1.0, true),
                    Catch::Contains("2 D + 7 + 8 = 29") && Catch::Contains("motion inputs"));
}

TEST_CASE("Trajectory descriptor cost: exact gradient through forward kinematics") {
  const auto robot = test::Robot();
  std::mt19937_64 rng(7);
  const Eigen::VectorXd w = test::UniformVector(kNumMotionDescriptors, 3);
  const Eigen::VectorXd mean = test::UniformVector(kNumMotionDescriptors, 4) * 0.1;
  const Eigen::VectorXd scale = Eigen::VectorXd::Constant(kNumMotionDescriptors, 0.7);
  const MotionDescriptorCost cost(robot, w, mean, scale);
  for (int T : {3, 10}) {
    Eigen::MatrixXd x = test::RandomTrajectory(*robot, T, &rng);
    const GradientCheck g = CheckCostGradient(cost, x);
    INFO("T " << T << ": " << g.Describe());
    CHECK(g.Passed(1e-6));
    x.col(T - 2) = x.col(T - 1);  // a pause before the goal
    CHECK(CheckCostGradient(cost, x).Passed(1e-6));
  }
  CHECK_THROWS_WITH(MotionDescriptorCost(robot, w, mean, -scale), Catch::Contains("positive"));
}

TEST_CASE("Trajectory descriptor cost: dense Hessian is the PSD position Hessian through the arm") {
  const auto robot = test::Robot();
  std::mt19937_64 rng(11);
  const Eigen::VectorXd w = test::UniformVector(kNumMotionDescriptors, 5);
  const Eigen::VectorXd scale = MotionDescriptorScales();
  const int T = 10;
  Eigen::MatrixXd x = test::RandomTrajectory(*robot, T, &rng);
  x.col(4) = x.col(5);  // a pause mid-way
  const WaypointStates s = KinematicStates(*robot, x);
  const Eigen::VectorXd mean = MotionDescriptors(s);
  const MotionDescriptorCost cost(robot, w, mean, scale);
  // The raw position Hessian against central differences of the exact position gradient.
  VectorFunction grad = [&](const Eigen::VectorXd& p, Eigen::MatrixXd* J) {
    WaypointStates sp = s;
    sp.position = Eigen::Map<const Eigen::Matrix3Xd>(p.data(), 3, T);
    Eigen::Matrix3Xd dp = Eigen::Matrix3Xd::Zero(3, T), dd = Eigen::Matrix3Xd::Zero(3, T);
    const Eigen::VectorXd z = StandardizedDescriptors(MotionDescriptors(sp), mean, scale);
    const Eigen::ArrayXd th = z.array() / kDescriptorClip;
    MotionDescriptorsBackward(sp, (w.array() * (1 - th.square()) / scale.array()).matrix(), &dp,
                              &dd);
    if (J) *J = DescriptorPositionHessian(sp, w, mean, scale, false);
    return Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(dp.data(), 3 * T));
  };
  const Eigen::VectorXd p0 = Eigen::Map<const Eigen::VectorXd>(s.position.data(), 3 * T);
  const GradientCheck hc = CheckJacobian(grad, p0, 1e-5);
  INFO("position Hessian: " << hc.Describe());
  // Entries reach ~3e4 / m^2 (the slow fractions' sigmoids are sharp); forward differences
  // (h = 1e-6 m) against central ones (1e-5 m) agree to 0.5% of the largest.
  CHECK(hc.Passed(1e-2));
  // PSD: the raw Hessian's negative eigenvalues set to 0, the rest kept.
  const Eigen::MatrixXd raw = DescriptorPositionHessian(s, w, mean, scale, false);
  const Eigen::MatrixXd psd = DescriptorPositionHessian(s, w, mean, scale, true);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> er(raw), ep(psd), ed(psd - raw);
  REQUIRE(er.eigenvalues().minCoeff() < -1e-3);  // this motion has negative curvature
  CHECK(ep.eigenvalues().minCoeff() > -1e-9);
  CHECK(ed.eigenvalues().minCoeff() > -1e-9);
  CHECK(ep.eigenvalues().maxCoeff() == Approx(er.eigenvalues().maxCoeff()).epsilon(1e-9));
  // Dense: dx' H dx = (J_p dx)' H_p (J_p dx), J_p dx the hand's velocity by central differences.
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(7 * T, 7 * T);
  cost.AddDenseHessian(x, 2.0, &H);
  CHECK((H - H.transpose()).norm() < 1e-9 * H.norm());
  for (int k = 0; k < 3; ++k) {
    const Eigen::MatrixXd dx = test::UniformVector(7 * T, 20 + k).reshaped(7, T);
    const double h = 1e-6;
    const Eigen::Matrix3Xd v = (KinematicStates(*robot, x + h * dx).position -
                                KinematicStates(*robot, x - h * dx).position) /
                               (2 * h);
    const Eigen::VectorXd vv = Eigen::Map<const Eigen::VectorXd>(v.data(), 3 * T);
    const Eigen::VectorXd d = Eigen::Map<const Eigen::VectorXd>(dx.data(), 7 * T);
    CHECK(d.dot(H * d) == Approx(2.0 * vv.dot(psd * vv)).epsilon(1e-5));
  }
}
