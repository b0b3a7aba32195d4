// core/interpolation: the dense path through the waypoints.
#include "core/interpolation.h"

#include <catch2/catch.hpp>

#include "tests/core/core_test_util.h"

using namespace stylecost;

TEST_CASE("Path interpolation passes through the waypoints with zero end velocity") {
  const Eigen::MatrixXd x = test::UniformMatrix(3, 6, 36);
  for (int t = 0; t < 6; ++t) CHECK((PathPoint(x, t) - x.col(t)).norm() < 1e-12);
  for (double a : {0.0, 1.0}) {
    const SplineWeights w = PathVelocityWeights(6, a == 0 ? 0 : 4, a);
    Eigen::VectorXd v = Eigen::VectorXd::Zero(3);
    for (int k = 0; k < 4; ++k)
      if (w.index[k] >= 0) v += w.weight[k] * x.col(w.index[k]);
    CHECK(v.norm() < 1e-12);
  }
}
