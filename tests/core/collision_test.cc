// Closed-form distances and the lower bounds that let far pairs skip FCL.
#include "core/collision/collision.h"

#include <catch2/catch.hpp>
#include <random>

#include "tests/core/core_test_util.h"

using namespace stylecost;

namespace {
// Minimum over a fine grid of t of the distance from a + t d to the box (an upper bound of the
// exact minimum, within the grid's resolution of it).
double BruteSegmentBox(const Eigen::Vector3d& a, const Eigen::Vector3d& d,
                       const Eigen::Vector3d& h) {
  double best = 1e9;
  for (int k = 0; k <= 4000; ++k) {
    const Eigen::Vector3d p = a + d * (k / 4000.0);
    best = std::min(best, (p.cwiseAbs() - h).cwiseMax(0.0).norm());
  }
  return best;
}
}  // namespace

TEST_CASE("Segment-box and segment-segment distances equal brute force") {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0, 1);
  std::uniform_real_distribution<double> u(0.05, 1.0);
  for (int it = 0; it < 3000; ++it) {
    const Eigen::Vector3d h(u(rng), u(rng), u(rng)), a(g(rng), g(rng), g(rng));
    Eigen::Vector3d d(g(rng), g(rng), g(rng));
    if (it % 3 == 0) d[it % 2] = 0;  // parallel to a face
    if (it % 7 == 0) d.setZero();    // a point
    const double exact = SegmentBoxDistance(a, d, h), brute = BruteSegmentBox(a, d, h);
    INFO("trial " << it);
    CHECK(exact <= brute + 1e-12);
    CHECK(exact >= brute - 1e-3 * d.norm() - 1e-12);  // grid step 1/4000 of the segment
    Eigen::Vector3d p1(g(rng), g(rng), g(rng)), d1(g(rng), g(rng), g(rng));
    if (it % 5 == 0) d1 = 0.7 * d;  // parallel segments
    double ss = 1e9;
    for (int k = 0; k <= 2000; ++k) {
      const Eigen::Vector3d p = a + d * (k / 2000.0);
      const double t =
          d1.squaredNorm() > 0 ? std::clamp((p - p1).dot(d1) / d1.squaredNorm(), 0.0, 1.0) : 0.0;
      ss = std::min(ss, (p - p1 - t * d1).norm());
    }
    const double sd = SegmentSegmentDistance(a, d, p1, d1);
    CHECK(sd <= ss + 1e-12);
    CHECK(sd >= ss - 1e-3 * d.norm() - 1e-12);
  }
}

TEST_CASE("A pair capped by its lower bound is at least the cap apart, in every scene") {
  int capped = 0, close = 0;
  double worst = -1;
  for (const char* scene : {"carry", "place", "handover"}) {
    const auto model = test::World(scene);
    const CollisionWorld& w = model->world();
    CollisionChecker checker(w);
    std::mt19937_64 rng(17);
    std::uniform_real_distribution<double> cap_of(-0.05, 0.3);
    for (int trial = 0; trial < 300; ++trial) {
      checker.SetConfiguration(test::RandomConfiguration(w.robot, &rng));
      for (int p = 0; p < static_cast<int>(w.pairs.size()); ++p) {
        const double full = checker.Distance(p).distance;  // no cap: FCL or the depth fallback
        const double cap = trial % 2 ? cap_of(rng) : full + 1e-4;  // caps just above it too
        double lb = 0;
        const PairDistance d = checker.Distance(p, cap, &lb);
        INFO(scene << " " << w.PairName(p) << ": distance " << full << ", cap " << cap);
        // FCL's GJK is not exact (within ~1e-4 relative): the bound may exceed its value by
        // that much, never by more.
        worst = std::max(worst, (lb - full) / std::max(0.01, std::abs(full)));
        if (d.capped) {
          CHECK(full >= cap);
          ++capped;
          if (full < cap + 0.01) ++close;
        } else {
          CHECK(d.distance == full);
        }
      }
    }
  }
  CHECK(worst < 2e-4);
  CHECK(capped > 1000);
  CHECK(close > 20);  // the bound is tight: it caps pairs within 1 cm of the cap
}
