// bench-distances (issue 26): FCL's signed distances against MuJoCo's contact distances on
// random configurations of each robot, and the planner's cheap lower bounds against the exact
// distances. A benchmark, not a test: it reports what it measured.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>

#include "core/collision/collision.h"
#include "core/error.h"
#include "core/file_util.h"
#include "tasks/robot_file.h"
#include "tasks/task.h"
#include "tools/cli/subcommand.h"

namespace stylecost {
namespace {

struct DistanceArgs {
  std::vector<std::string> robots;  // default: every shipped robot
  std::vector<std::string> scenes{"carry", "place", "handover"};
  int count = 2000;
  uint64_t seed = 1;
  double cap = 0.05;  // m: the lower bound is checked where it caps a pair at this distance
  bool self_pairs = false;  // also print each arm-arm pair's smallest sampled distance
  std::string json;
};

double Median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

int RunDistances(const DistanceArgs& a) {
  const std::vector<std::string> robots = a.robots.empty() ? ShippedRobots() : a.robots;
  nlohmann::json out = {{"benchmark", "bench-distances"},
                        {"count", a.count},
                        {"seed", a.seed},
                        {"cap_m", a.cap},
                        {"results", nlohmann::json::array()}};
  std::printf("%-8s %-9s %8s %8s %7s %9s %9s %8s %9s %9s %11s\n", "robot", "scene", "contacts",
              "shallow", "in_1mm", "med_mm", "p99_mm", "deep_mm", "bounds", "bound_viol",
              "max_viol_mm");
  for (const std::string& robot : robots)
    for (const std::string& scene : a.scenes) {
      const auto model = LoadScene(DefaultAssetsDir() + "/scenes/" + scene + "/scene.xml", robot);
      const CollisionWorld& w = model->world();
      CollisionChecker checker(w);
      std::map<std::pair<std::string, std::string>, int> pair_of;
      for (size_t p = 0; p < w.pairs.size(); ++p) {
        const std::string s1 = w.shape(w.pairs[p][0]).name, s2 = w.shape(w.pairs[p][1]).name;
        pair_of[{s1, s2}] = pair_of[{s2, s1}] = static_cast<int>(p);
      }
      std::mt19937_64 rng(a.seed);
      // |FCL - MuJoCo| for shallow contacts (MuJoCo's depth under 1 cm) and for deep ones: for
      // deep ones the two measure penetration differently (MuJoCo 2.2.2's capsule-box and
      // convex tests), so only the shallow ones are held to 1 mm.
      std::vector<double> shallow, deep;
      std::vector<double> pair_min(w.pairs.size(), 1e9);
      int contacts = 0, unmatched = 0, bounds = 0, violations = 0;
      double max_violation = 0;  // largest (lower bound - distance) over capped pairs, m
      for (int i = 0; i < a.count; ++i) {
        Eigen::VectorXd q(w.robot.dof());
        for (int j = 0; j < q.size(); ++j) {
          const double lo = std::isfinite(w.robot.lower[j]) ? w.robot.lower[j] : -M_PI;
          const double hi = std::isfinite(w.robot.upper[j]) ? w.robot.upper[j] : M_PI;
          q[j] = std::uniform_real_distribution<double>(lo, hi)(rng);
        }
        checker.SetConfiguration(q);
        // MuJoCo may report several contacts for one pair (a capsule on a box: both ends);
        // FCL's signed distance is the pair's deepest point: compare with the smallest.
        std::map<int, double> deepest;
        for (const MujocoContact& c : MujocoContactList(*model, q)) {
          const auto it = pair_of.find({c.geom1, c.geom2});
          if (it == pair_of.end()) {
            ++unmatched;  // a pair the planner does not check
            continue;
          }
          auto [at, fresh] = deepest.emplace(it->second, c.dist);
          if (!fresh) at->second = std::min(at->second, c.dist);
        }
        for (const auto& [pair, dist] : deepest) {
          ++contacts;
          const double e = std::abs(checker.Distance(pair).distance - dist);
          (dist > -0.01 ? shallow : deep).push_back(e);
        }
        for (size_t p = 0; a.self_pairs && p < w.pairs.size(); ++p)
          if (w.IsArmShape(w.pairs[p][1]))
            pair_min[p] = std::min(pair_min[p], checker.Distance(static_cast<int>(p)).distance);
        for (size_t p = 0; p < w.pairs.size(); ++p) {
          double lb = 0;
          const PairDistance capped = checker.Distance(static_cast<int>(p), a.cap, &lb);
          if (!capped.capped) continue;
          ++bounds;
          const double exact = checker.Distance(static_cast<int>(p)).distance;
          violations += lb > exact + 1e-8;  // beyond rounding
          max_violation = std::max(max_violation, lb - exact);
        }
      }
      const int within = static_cast<int>(
          std::count_if(shallow.begin(), shallow.end(), [](double e) { return e <= 1e-3; }));
      const double in_1mm = shallow.empty() ? 1.0 : within / static_cast<double>(shallow.size());
      std::vector<double> s99 = shallow;
      std::sort(s99.begin(), s99.end());
      const double p99 = s99.empty() ? 0 : 1e3 * s99[static_cast<size_t>(0.99 * (s99.size() - 1))];
      const double deep_max = deep.empty() ? 0 : 1e3 * *std::max_element(deep.begin(), deep.end());
      std::printf("%-8s %-9s %8d %8zu %6.1f%% %9.4f %9.4f %8.1f %9d %9d %11.2e\n", robot.c_str(),
                  scene.c_str(), contacts, shallow.size(), 100 * in_1mm, 1e3 * Median(shallow), p99,
                  deep_max, bounds, violations, 1e3 * max_violation);
      for (size_t p = 0; a.self_pairs && p < w.pairs.size(); ++p)
        if (w.IsArmShape(w.pairs[p][1]))
          std::printf("  self pair %-40s smallest sampled distance %8.4f m\n",
                      w.PairName(static_cast<int>(p)).c_str(), pair_min[p]);
      out["results"].push_back({{"robot", robot},
                                {"scene", scene},
                                {"contacts", contacts},
                                {"unmatched_contacts", unmatched},
                                {"shallow_contacts", shallow.size()},
                                {"shallow_within_1mm", in_1mm},
                                {"shallow_median_abs_diff_mm", 1e3 * Median(shallow)},
                                {"shallow_p99_abs_diff_mm", p99},
                                {"deep_max_abs_diff_mm", deep_max},
                                {"capped_pairs", bounds},
                                {"lower_bound_above_distance", violations},
                                {"max_bound_minus_distance_mm", 1e3 * max_violation}});
    }
  if (!a.json.empty()) {
    WriteFileAtomic(a.json, out.dump(2) + "\n");
    std::printf("wrote %s\n", a.json.c_str());
  }
  return 0;
}

}  // namespace

Subcommand AddBenchDistances(CLI::App* app) {
  auto a = std::make_shared<DistanceArgs>();
  auto* c = app->add_subcommand(
      "bench-distances",
      "Benchmark collision distances: FCL's against MuJoCo's contact distances, and the "
      "planner's lower bounds against exact distances, on random configurations of each robot");
  c->add_option("--robots", a->robots, "Robots (default: every shipped one)")->delimiter(',');
  c->add_option("--scenes", a->scenes, "Scenes")->delimiter(',');
  c->add_option("-n,--count", a->count, "Configurations per robot and scene")
      ->check(CLI::Range(1, 10000000));
  c->add_option("--seed", a->seed, "Random seed");
  c->add_option("--cap", a->cap, "Distance (m) at which the lower bound is checked")
      ->check(CLI::Range(1e-4, 10.0));
  c->add_flag("--self-pairs", a->self_pairs,
              "Also print each arm-arm pair's smallest distance over the configurations");
  c->add_option("--json", a->json, "Write the figures to this JSON file");
  return {c, [a] { return RunDistances(*a); }};
}

}  // namespace stylecost
