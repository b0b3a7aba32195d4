// core/neural_cost: the MLP's backpropagation and the neural cost's gradient and Gauss-Newton
// Hessian against finite differences.
#include "core/neural_cost.h"

#include <Eigen/Eigenvalues>
#include <catch2/catch.hpp>

#include "core/gradient_check.h"
#include "core/style_features.h"
#include "tests/core/core_test_util.h"
#include "tests/core/style_test_util.h"

using namespace stylecost;

using stylecost::test::RandomTrajectory;
using stylecost::test::Robot;

TEST_CASE("MLP backpropagation matches finite differences (parameters and inputs, with dropout)") {
  Mlp net({5, 7, 4, 3}, 3);
  const Eigen::MatrixXd Z = test::UniformMatrix(5, 6, 5);
  for (double dropout : {0.0, 0.3}) {
    std::mt19937_64 rng(9);
    Mlp::Cache cache;
    const Eigen::MatrixXd Y = net.Forward(Z, &cache, dropout, &rng);
    // L = sum Y^2 with the same dropout masks.
    Eigen::VectorXd grad = Eigen::VectorXd::Zero(net.num_params());
    const Eigen::MatrixXd dZ = net.Backward(cache, 2 * Y, &grad);
    auto loss = [&](const Mlp& m, const Eigen::MatrixXd& z) {
      std::mt19937_64 r(9);
      return m.Forward(z, nullptr, dropout, &r).squaredNorm();
    };
    VectorFunction fp = [&](const Eigen::VectorXd& p, Eigen::MatrixXd* J) {
      Mlp m = net;
      m.set_params(p);
      if (J) *J = grad.transpose();
      return Eigen::VectorXd::Constant(1, loss(m, Z));
    };
    INFO("dropout " << dropout);
    CHECK(CheckJacobian(fp, net.params()).Passed(1e-6));
    VectorFunction fz = [&](const Eigen::VectorXd& z, Eigen::MatrixXd* J) {
      if (J) *J = Eigen::Map<const Eigen::VectorXd>(dZ.data(), dZ.size()).transpose();
      return Eigen::VectorXd::Constant(
          1, loss(net, Eigen::Map<const Eigen::MatrixXd>(z.data(), 5, 6)));
    };
    CHECK(CheckJacobian(fz, Eigen::Map<const Eigen::VectorXd>(Z.data(), Z.size())).Passed(1e-6));
  }
  // The input Jacobian of one column.
  const Eigen::VectorXd z = Z.col(2);
  VectorFunction fy = [&](const Eigen::VectorXd& v, Eigen::MatrixXd* J) {
    if (J) *J = net.InputJacobian(v);
    return Eigen::VectorXd(net.Forward(v, nullptr));
  };
  CHECK(CheckJacobian(fy, z).Passed(1e-6));
}

TEST_CASE("Neural cost: gradient matches finite differences, Gauss-Newton Hessian is PSD") {
  const auto robot = Robot();
  std::mt19937_64 rng(2);
  for (int context : {2, 3}) {
    const int n = NeuralInputSize(7, context);
    Mlp net({n, 42, 21, 21}, 4);
    Eigen::VectorXd mean = test::UniformVector(n, context) * 0.1,
                    scale = Eigen::VectorXd::Constant(n, 0.8);
    const NeuralCost cost(robot, net, mean, scale);
    REQUIRE(cost.context() == context);
    for (int T : {3, 4, 10}) {
      for (int k = 0; k < 3; ++k) {
        const Eigen::MatrixXd x = RandomTrajectory(*robot, T, &rng);
        const GradientCheck g = CheckCostGradient(cost, x);
        INFO("context " << context << ", T = " << T << ": " << g.Describe());
        CHECK(g.Passed(1e-6));
        CHECK(cost.Eval(x, nullptr) == Approx(cost.Value(KinematicStates(*robot, x))));
        BlockTridiagonal H(7, T);
        cost.AddHessian(x, 1.0, &H);
        const Eigen::MatrixXd Hd = H.ToDense();
        const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(Hd);
        CHECK(es.eigenvalues().minCoeff() > -1e-9 * es.eigenvalues().maxCoeff());
        CHECK(es.eigenvalues().maxCoeff() > 0);
        // Gauss-Newton from the finite-difference Jacobian of the stacked outputs y_t:
        // 2 J^T J. Context 2 is exactly that; context 3 is the banded PSD bound above it
        // (core/neural_cost.h): it matches inside the band except on the diagonal, and
        // H - GN is PSD.
        auto outputs = [&](const Eigen::MatrixXd& xx) {
          const Eigen::MatrixXd y =
              cost.mlp().Forward(cost.Normalized(KinematicStates(*robot, xx)), nullptr);
          return Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(y.data(), y.size()));
        };
        const Eigen::VectorXd y0 = outputs(x);
        Eigen::MatrixXd J(y0.size(), x.size());
        for (int i = 0; i < x.size(); ++i) {
          Eigen::MatrixXd xp = x, xm = x;
          xp.data()[i] += 1e-6;
          xm.data()[i] -= 1e-6;
          J.col(i) = (outputs(xp) - outputs(xm)) / 2e-6;
        }
        const Eigen::MatrixXd GN = 2 * cost.output_scale() * J.transpose() * J;
        const double tol = 1e-5 * (1 + GN.cwiseAbs().maxCoeff());
        if (context == 2) {
          CHECK((Hd - GN).cwiseAbs().maxCoeff() < tol);
        } else {
          for (int a = 0; a + 1 < T; ++a)
            CHECK((Hd.block(7 * (a + 1), 7 * a, 7, 7) - GN.block(7 * (a + 1), 7 * a, 7, 7))
                      .cwiseAbs()
                      .maxCoeff() < tol);
          const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> ed(Hd - GN);
          CHECK(ed.eigenvalues().minCoeff() > -tol);
          if (T > 3) CHECK((Hd - GN).cwiseAbs().maxCoeff() > 1e-3 * GN.cwiseAbs().maxCoeff());
        }
      }
    }
  }
  CHECK_THROWS_WITH(
      NeuralCost(robot, Mlp({20, 4, 3}, 1), Eigen::VectorXd::Zero(20), Eigen::VectorXd::Ones(20)),
      Catch::Contains("this arm needs 2 D + 7 = 21 (or 3 D + 7 = 28 with context 3)"));
}
