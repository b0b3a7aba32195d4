// Every cost and every constraint goes through the one shared finite-difference checker.
#include <catch2/catch.hpp>

#include "core/gradient_check.h"
#include "core/planning/constraints.h"
#include "core/trajectory.h"
#include "tests/core/core_test_util.h"

using namespace stylecost;

TEST_CASE("SSD and weighted sums: gradient and exact Hessian match finite differences") {
  std::mt19937_64 rng(3);
  for (int T : {3, 10, 25}) {
    const Eigen::MatrixXd x = test::UniformMatrix(7, T, T);
    SsdCost ssd;
    const GradientCheck g = CheckCostGradient(ssd, x);
    INFO("T = " << T << ": " << g.Describe());
    CHECK(g.Passed(1e-6));
    CHECK(CheckCostHessian(ssd, x).Passed(1e-5));
    WeightedSumCost sum;
    sum.AddCost("a", std::make_shared<SsdCost>(), 0.3);
    sum.AddCost("b", std::make_shared<SsdCost>(), 2.0);
    CHECK(CheckCostGradient(sum, x).Passed(1e-6));
    CHECK(CheckCostHessian(sum, x).Passed(1e-5));
    CHECK(sum.Eval(x, nullptr) == Approx(2.3 * ssd.Eval(x, nullptr)));
  }
}

TEST_CASE("The checker catches a wrong gradient") {
  // A deliberately wrong analytic derivative must fail the check.
  VectorFunction f = [](const Eigen::VectorXd& v, Eigen::MatrixXd* J) {
    Eigen::VectorXd out(1);
    out[0] = v.squaredNorm();
    if (J) *J = 3.0 * v.transpose();  // should be 2 v^T
    return out;
  };
  CHECK_FALSE(CheckJacobian(f, Eigen::VectorXd::Constant(3, 0.5)).Passed(1e-3));
}

TEST_CASE("Pair distances: gradient matches finite differences on every pair of every scene") {
  for (const char* scene : {"carry", "place", "handover"}) {
    const auto model = test::World(scene);
    const CollisionWorld& w = model->world();
    CollisionChecker checker(w);
    std::mt19937_64 rng(11);
    int checked = 0, outliers = 0;
    for (int trial = 0; trial < 40; ++trial) {
      const Eigen::VectorXd q0 = test::RandomConfiguration(w.robot, &rng);
      for (int p = 0; p < static_cast<int>(w.pairs.size()); ++p) {
        checker.SetConfiguration(q0);
        if (checker.Distance(p).distance > 0.3) continue;
        VectorFunction f = [&](const Eigen::VectorXd& q, Eigen::MatrixXd* J) {
          checker.SetConfiguration(q);
          const PairDistance d = checker.Distance(p);
          if (J) {
            Eigen::VectorXd gq(q.size());
            checker.DistanceGradient(p, d, gq);
            *J = gq.transpose();
          }
          return Eigen::VectorXd::Constant(1, d.distance);
        };
        const GradientCheck g = CheckJacobian(f, q0, 1e-5);
        // Distances are not differentiable where the nearest feature switches (a segment end,
        // a box edge): a few random points land next to one.
        if (g.max_abs_error > 1e-3) {
          UNSCOPED_INFO(scene << " pair " << w.PairName(p) << ": " << g.Describe());
          ++outliers;
        }
        ++checked;
      }
    }
    CHECK(checked > 50);
    CHECK(outliers <= checked / 50);
  }
}

TEST_CASE("Path constraints: Jacobian matches finite differences") {
  const auto model = test::World("carry");
  const CollisionWorld& w = model->world();
  CollisionChecker checker(w);
  std::mt19937_64 rng(5);
  for (const auto& [T, grouped] :
       {std::pair{3, false}, std::pair{10, false}, std::pair{10, true}}) {
    PathConstraintOptions opt;
    opt.group_by_shape = grouped;
    PathConstraints cons(w, T, opt);
    for (int trial = 0; trial < 3; ++trial) {
      Eigen::MatrixXd x(w.robot.dof(), T);
      const Eigen::VectorXd a = test::RandomConfiguration(w.robot, &rng);
      const Eigen::VectorXd b = test::RandomConfiguration(w.robot, &rng);
      x = StraightLine(a, b, T);
      for (int t = 1; t + 1 < T; ++t)
        x.col(t) += 0.1 * test::UniformVector(w.robot.dof(), 100 * T + t);
      const int D = w.robot.dof();
      VectorFunction f = [&](const Eigen::VectorXd& z, Eigen::MatrixXd* J) {
        Eigen::MatrixXd xx = x;
        for (int t = 1; t + 1 < T; ++t) xx.col(t) = z.segment((t - 1) * D, D);
        Eigen::VectorXd g, jv;
        cons.Eval(xx, &checker, &g, J ? &jv : nullptr);
        if (J) {
          J->setZero(cons.num_rows(), cons.num_variables());
          for (int k = 0; k < cons.num_nonzeros(); ++k)
            (*J)(cons.jac_rows()[k], cons.jac_cols()[k]) += jv[k];
        }
        return g;
      };
      Eigen::VectorXd z(D * (T - 2));
      for (int t = 1; t + 1 < T; ++t) z.segment((t - 1) * D, D) = x.col(t);
      const GradientCheck g = CheckJacobian(f, z, 1e-5);
      INFO("T = " << T << " row " << (g.worst_row >= 0 ? cons.RowName(g.worst_row) : "") << ": "
                  << g.Describe());
      CHECK(g.max_abs_error < 2e-3);
    }
  }
}

TEST_CASE("Point Hessian contraction matches finite differences of the point Jacobian") {
  const auto model = test::World("carry");
  const RobotModel& r = model->world().robot;
  std::mt19937_64 rng(8);
  KinematicsData kin;
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::VectorXd q0 = test::RandomConfiguration(r, &rng);
    kin.Compute(r, q0);
    const int b = r.ee_body;
    const Eigen::Vector3d local(0.01, -0.02, 0.12);
    const Eigen::Vector3d n = Eigen::Vector3d(0.3, -0.5, 0.8).normalized();
    // f(q) = n^T J(q)^T for the material point: its Jacobian is the contracted Hessian.
    VectorFunction f = [&](const Eigen::VectorXd& q, Eigen::MatrixXd* Jout) {
      KinematicsData k;
      k.Compute(r, q);
      const Eigen::Vector3d p = k.body_pose(b) * local;
      Eigen::MatrixXd J(3, r.dof());
      k.PointJacobian(r, b, p, J);
      if (Jout) {
        Jout->setZero(r.dof(), r.dof());
        k.AddPointHessian(r, b, p, n, 1.0, *Jout);
      }
      return Eigen::VectorXd(J.transpose() * n);
    };
    const GradientCheck g = CheckJacobian(f, q0, 1e-6);
    INFO(g.Describe());
    CHECK(g.Passed(1e-6));
  }
}

TEST_CASE("Constraint Hessian matches finite differences where nearest points do not slide") {
  // Arm against the table only, with the hand above it: capsule ends against a flat face, where
  // the kinematic and soft-min terms are the whole curvature.
  const auto model = test::World("handover");
  CollisionWorld w = model->world();
  std::vector<Shape> table;
  for (const Shape& s : w.obstacles)
    if (s.name == "table") table.push_back(s);
  w.obstacles = table;
  w.pairs.clear();
  for (int a = 0; a < static_cast<int>(w.robot.shapes.size()); ++a)
    if (w.robot.shapes[a].name == "hand_g" || w.robot.shapes[a].name == "wrist_2_g")
      w.pairs.push_back({a, static_cast<int>(w.robot.shapes.size())});
  CollisionChecker checker(w);
  const int T = 4, D = w.robot.dof();
  PathConstraintOptions opt;
  opt.cap_distance = 0.5;
  opt.softmin_temperature = 0.02;
  opt.path_joint_limits = false;
  PathConstraints cons(w, T, opt);
  // Hand pointing down, low over the table, moving sideways.
  Eigen::VectorXd a(7), b(7);
  a << 0.3, 1.2, 0.1, 1.3, 0.2, 0.6, 0.0;
  b << -0.3, 1.1, -0.1, 1.4, -0.2, 0.7, 0.3;
  Eigen::MatrixXd x = StraightLine(a, b, T);
  x.col(1) += Eigen::VectorXd::Constant(D, 0.03);
  Eigen::VectorXd g;
  cons.Eval(x, &checker, &g, nullptr);
  REQUIRE(g.maxCoeff() < 0.45);  // the rows are active (not capped)
  const Eigen::VectorXd lambda = Eigen::VectorXd::LinSpaced(cons.num_rows(), -1.0, -0.5);
  VectorFunction f = [&](const Eigen::VectorXd& z, Eigen::MatrixXd* Hout) {
    Eigen::MatrixXd xx = x;
    for (int t = 1; t + 1 < T; ++t) xx.col(t) = z.segment((t - 1) * D, D);
    Eigen::VectorXd gv, jv;
    cons.Eval(xx, &checker, &gv, &jv);
    Eigen::VectorXd lg = Eigen::VectorXd::Zero(cons.num_variables());
    for (int k = 0; k < cons.num_nonzeros(); ++k)
      lg[cons.jac_cols()[k]] += lambda[cons.jac_rows()[k]] * jv[k];
    if (Hout) {
      Hout->setZero(cons.num_variables(), cons.num_variables());
      cons.AddHessian(xx, &checker, lambda, *Hout);
    }
    return lg;
  };
  Eigen::VectorXd z(D * (T - 2));
  for (int t = 1; t + 1 < T; ++t) z.segment((t - 1) * D, D) = x.col(t);
  Eigen::MatrixXd H;
  f(z, &H);
  CHECK(H.cwiseAbs().maxCoeff() > 0.05);  // a real curvature, not an empty matrix
  const GradientCheck h = CheckJacobian(f, z, 1e-6);
  INFO(h.Describe() << "; max |H| " << H.cwiseAbs().maxCoeff());
  CHECK(h.max_abs_error < 1e-3);
}
