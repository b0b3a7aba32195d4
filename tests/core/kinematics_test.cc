#include <catch2/catch.hpp>

#include "core/gradient_check.h"
#include "core/interpolation.h"
#include "tests/core/core_test_util.h"

using namespace stylecost;

TEST_CASE("Arm dimensions: straight up, the hand centre is 1.26 m above the base") {
  const auto model = test::World("carry");
  const RobotModel& r = model->world().robot;
  KinematicsData kin;
  kin.Compute(r, Eigen::VectorXd::Zero(7));
  // Jaco 2 7-DOF: D1 + D2 + D3 + D4 + D5 + D6 + D7 = 0.2755 + 0.41 + 0.3111 + 0.1038 + 0.16.
  CHECK(kin.EePose(r).translation().z() - r.base_position.z() == Approx(1.2604).margin(1e-3));
  CHECK(kin.EePose(r).linear().col(2).z() == Approx(1.0));
}

TEST_CASE("Point Jacobian of the end effector matches finite differences") {
  const auto model = test::World("carry");
  const RobotModel& r = model->world().robot;
  std::mt19937_64 rng(4);
  KinematicsData kin;
  for (int i = 0; i < 10; ++i) {
    const Eigen::VectorXd q0 = test::RandomConfiguration(r, &rng);
    kin.Compute(r, q0);
    const Eigen::Vector3d p_local =
        kin.body_pose(r.ee_body).inverse() * kin.EePose(r).translation();
    VectorFunction f = [&](const Eigen::VectorXd& q, Eigen::MatrixXd* J) {
      KinematicsData k;
      k.Compute(r, q);
      const Eigen::Vector3d p = k.body_pose(r.ee_body) * p_local;
      if (J) {
        J->resize(3, r.dof());
        k.PointJacobian(r, r.ee_body, p, *J);
      }
      return Eigen::VectorXd(p);
    };
    CHECK(CheckJacobian(f, q0).Passed(1e-7));
  }
}
