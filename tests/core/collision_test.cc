// Closed-form distances and the lower bounds that let far pairs skip FCL.
#include "core/collision/collision.h"

#include <catch2/catch.hpp>
#include <random>

#include "core/gradient_check.h"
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

namespace {
// Distance from p to the solid cylinder of radius R and half-height H about z.
double PointCylinder(const Eigen::Vector3d& p, double R, double H) {
  const double dr = std::max(0.0, std::hypot(p.x(), p.y()) - R);
  const double dz = std::max(0.0, std::abs(p.z()) - H);
  return std::hypot(dr, dz);
}
}  // namespace

TEST_CASE("Segment-cylinder distance equals brute force and is attained where it says") {
  std::mt19937_64 rng(9);
  std::normal_distribution<double> g(0, 0.5);
  std::uniform_real_distribution<double> u(0.02, 0.5);
  for (int it = 0; it < 3000; ++it) {
    const double R = u(rng), H = u(rng);
    const Eigen::Vector3d a(g(rng), g(rng), g(rng));
    Eigen::Vector3d d(g(rng), g(rng), g(rng));
    if (it % 4 == 0) d.head<2>().setZero();  // along the axis
    if (it % 4 == 1) d.z() = 0;              // across it
    if (it % 9 == 0) d.setZero();            // a point
    double t = -1;
    const double exact = SegmentCylinderDistance(a, d, R, H, &t);
    double brute = 1e9;
    for (int k = 0; k <= 4000; ++k)
      brute = std::min(brute, PointCylinder(a + d * (k / 4000.0), R, H));
    INFO("trial " << it);
    REQUIRE(t >= 0);
    REQUIRE(t <= 1);
    CHECK(exact == Approx(PointCylinder(a + t * d, R, H)).margin(1e-12));
    CHECK(exact <= brute + 1e-12);
    CHECK(exact >= brute - 1e-3 * d.norm() - 1e-12);
  }
}

TEST_CASE("Closed-form pair distances equal FCL's in every scene, nearest points included") {
  // FCL's GJK (libccd) is within ~1.3e-4 relative of the exact distance; the closed forms are
  // exact, so the two agree to that, and their nearest points and normals describe the same
  // pair geometry. Pairs whose cores touch or cross take the same depth fallback either way.
  int compared = 0, apart = 0;
  double worst = 0;
  for (const char* scene : {"carry", "place", "handover"}) {
    const auto model = test::World(scene);
    const CollisionWorld& w = model->world();
    CollisionChecker exact(w), fcl(w);
    fcl.set_closed_form(false);
    std::mt19937_64 rng(23);
    for (int trial = 0; trial < 200; ++trial) {
      const Eigen::VectorXd q = test::RandomConfiguration(w.robot, &rng);
      exact.SetConfiguration(q);
      fcl.SetConfiguration(q);
      for (int p = 0; p < static_cast<int>(w.pairs.size()); ++p) {
        const PairDistance de = exact.Distance(p), df = fcl.Distance(p);
        INFO(scene << " " << w.PairName(p) << ": closed form " << de.distance << ", FCL "
                   << df.distance);
        const double tol = 2e-4 * std::abs(df.distance) + 2e-7;
        CHECK(std::abs(de.distance - df.distance) <= tol);
        worst = std::max(worst, std::abs(de.distance - df.distance) / tol);
        ++compared;
        if (de.distance <= 1e-3) continue;
        ++apart;
        // Apart: the witnesses are distance apart along the normal, as FCL's are.
        CHECK((de.point_a - de.point_b).norm() == Approx(de.distance).margin(1e-9));
        CHECK((de.point_a - de.point_b).dot(de.normal) == Approx(de.distance).margin(1e-9));
        CHECK(de.normal.dot(df.normal) > 0.99);
      }
    }
    CHECK(exact.fcl_queries() == 0);  // every pair of the shipped scenes has a closed form
    CHECK(exact.narrow_queries() == fcl.fcl_queries());
  }
  CHECK(apart > 10000);
  INFO("worst difference over tolerance " << worst);
  CHECK(worst <= 1.0);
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

namespace {

// The hull of a prism: the ring (x, y) at z0 and at z1, faces by construction (Finish orients
// them).
std::shared_ptr<ConvexHull> Prism(const std::vector<Eigen::Vector2d>& ring, double z0, double z1) {
  auto h = std::make_shared<ConvexHull>();
  const int n = static_cast<int>(ring.size());
  for (double z : {z0, z1})
    for (const Eigen::Vector2d& p : ring) h->vertices.emplace_back(p.x(), p.y(), z);
  for (int i = 1; i + 1 < n; ++i) {
    h->faces.push_back({0, i + 1, i});
    h->faces.push_back({n, n + i, n + i + 1});
  }
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    h->faces.push_back({i, j, n + j});
    h->faces.push_back({i, n + j, n + i});
  }
  h->Finish("test prism");
  return h;
}

}  // namespace

TEST_CASE("A convex hull of a box measures as the box and its gradients match differences") {
  CollisionWorld w = test::World("place")->world();
  const int na = static_cast<int>(w.robot.shapes.size());
  // A box in the arm's reach, and its hull at the same pose.
  Shape box;
  box.name = "box";
  box.type = Shape::Type::kBox;
  box.size = Eigen::Vector3d(0.12, 0.08, 0.1);
  box.pose.translation() = w.robot.base_position + Eigen::Vector3d(0.35, 0.1, 0.15);
  box.pose.linear() = Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()).matrix();
  Shape hull = box;
  hull.name = "hull";
  hull.type = Shape::Type::kConvex;
  const Eigen::Vector3d& h = box.size;
  hull.hull =
      Prism({{-h.x(), -h.y()}, {h.x(), -h.y()}, {h.x(), h.y()}, {-h.x(), h.y()}}, -h.z(), h.z());
  REQUIRE(hull.hull->normals.size() == 12);
  REQUIRE(hull.hull->edges.size() == 18);  // 12 box edges and 6 face diagonals
  CHECK(hull.BoundingRadius() == Approx(h.norm()));
  w.obstacles = {box, hull};
  w.pairs.clear();
  for (int a = 0; a < na; ++a) {
    w.pairs.push_back({a, na});
    w.pairs.push_back({a, na + 1});
  }
  // The same world with each arm capsule replaced by an octagonal prism about its axis: a
  // convex arm against the box.
  CollisionWorld wc = w;
  for (Shape& s : wc.robot.shapes) {
    std::vector<Eigen::Vector2d> ring;
    for (int i = 0; i < 8; ++i)
      ring.emplace_back(s.size[0] * std::cos(i * M_PI / 4), s.size[0] * std::sin(i * M_PI / 4));
    const double half = s.type == Shape::Type::kCapsule ? s.size[1] + s.size[0] : s.size[0];
    s.type = Shape::Type::kConvex;
    s.hull = Prism(ring, -half, half);
  }
  CollisionChecker checker(w), convex(wc);
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> cap_of(-0.05, 0.3);
  int apart = 0, touching = 0, checked = 0, outliers = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const Eigen::VectorXd q = test::RandomConfiguration(w.robot, &rng);
    checker.SetConfiguration(q);
    convex.SetConfiguration(q);
    for (int a = 0; a < na; ++a) {
      const double db = checker.Distance(2 * a).distance, dh = checker.Distance(2 * a + 1).distance;
      INFO(w.robot.shapes[a].name << ": box " << db << ", hull " << dh);
      if (db > 1e-4) {  // apart: GJK on the hull equals the exact box distance
        CHECK(std::abs(dh - db) <= 1e-5 + 2e-4 * db);
        ++apart;
      } else if (db < -1e-4) {  // penetrating: the separating-axis depth, never above 0
        CHECK(dh < 0);
        ++touching;
      }
    }
    // Lower bounds of hull pairs (an arm hull against both) never exceed the distance.
    for (int p = 0; p < static_cast<int>(wc.pairs.size()); ++p) {
      const double full = convex.Distance(p).distance;
      double lb = 0;
      const PairDistance c = convex.Distance(p, cap_of(rng), &lb);
      INFO(wc.PairName(p) << ": distance " << full << ", bound " << lb);
      if (c.capped) CHECK(full >= c.distance);
      CHECK(lb <= full + 2e-4 * std::max(0.01, std::abs(full)));
    }
    // Gradients of hull pairs against central differences, apart and penetrating.
    if (trial % 4) continue;
    for (CollisionChecker* ck : {&checker, &convex})
      for (int p = 0; p < static_cast<int>(w.pairs.size()); ++p) {
        ck->SetConfiguration(q);
        const Shape& sa = ck->world().shape(ck->world().pairs[p][0]);
        const Shape& sb = ck->world().shape(ck->world().pairs[p][1]);
        if (sa.type != Shape::Type::kConvex && sb.type != Shape::Type::kConvex) continue;
        if (ck->Distance(p).distance > 0.3) continue;
        VectorFunction f = [&](const Eigen::VectorXd& x, Eigen::MatrixXd* J) {
          ck->SetConfiguration(x);
          const PairDistance d = ck->Distance(p);
          if (J) {
            Eigen::VectorXd g(x.size());
            ck->DistanceGradient(p, d, g);
            *J = g.transpose();
          }
          return Eigen::VectorXd::Constant(1, d.distance);
        };
        // Not differentiable where the nearest feature or the deepest axis switches.
        if (CheckJacobian(f, q, 1e-6).max_abs_error > 1e-3) ++outliers;
        ++checked;
      }
  }
  CHECK(apart > 500);
  CHECK(touching > 20);
  CHECK(checked > 200);
  CHECK(outliers <= checked / 20);
}

TEST_CASE("A hull against a sphere: exact apart and never above the exact distance when touching") {
  std::vector<Eigen::Vector2d> ring;
  for (int i = 0; i < 6; ++i)
    ring.emplace_back(0.05 * std::cos(i * M_PI / 3), 0.05 * std::sin(i * M_PI / 3));
  std::shared_ptr<ConvexHull> prism = Prism(ring, -0.1, 0.1);
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> u(-1, 1);
  int apart = 0, touching = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    CollisionWorld w;
    RobotModel& r = w.robot;
    r.bodies.push_back(Body{"b", -1, Eigen::Isometry3d::Identity(), 0});
    r.joint_names = {"j"};
    r.lower = Eigen::VectorXd::Constant(1, -M_PI);
    r.upper = Eigen::VectorXd::Constant(1, M_PI);
    r.home = Eigen::VectorXd::Zero(1);
    r.ee_body = 0;
    Shape ball;
    ball.name = "ball";
    ball.type = Shape::Type::kSphere;
    ball.size[0] = 0.02 + 0.03 * (u(rng) + 1);
    ball.body = 0;
    ball.pose.translation() = Eigen::Vector3d(0.09 * u(rng), 0.09 * u(rng), 0.15 * u(rng));
    r.shapes = {ball};
    Shape hull;
    hull.name = "hull";
    hull.type = Shape::Type::kConvex;
    hull.hull = prism;
    hull.pose.linear() =
        Eigen::AngleAxisd(3 * u(rng), Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized())
            .matrix();
    w.obstacles = {hull};
    w.pairs = {{0, 1}};
    CollisionChecker checker(w);
    checker.SetConfiguration(Eigen::VectorXd::Zero(1));
    const double exact =
        test::HullPointDistance(*prism, hull.pose.inverse() * ball.pose.translation()) -
        ball.size[0];
    const double d = checker.Distance(0).distance;
    INFO("trial " << trial << ": checker " << d << ", exact " << exact);
    if (exact > 1e-6) {
      CHECK(std::abs(d - exact) <= 1e-6 + 2e-4 * exact);
      ++apart;
    } else {
      CHECK(d <= exact + 1e-9);
      ++touching;
    }
  }
  CHECK(apart > 500);
  CHECK(touching > 500);
}
