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
  std::printf("%-8s %-9s %8s %9s %10s %10s %9s %10s %10s\n", "robot", "scene", "contacts",
              "unmatched", "med_mm", "max_mm", "bounds", "bound_viol", "min_gap_mm");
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
      std::vector<double> diff;
      int contacts = 0, unmatched = 0, bounds = 0, violations = 0;
      double min_gap = INFINITY;  // smallest (distance - lower bound) over capped pairs, m
      for (int i = 0; i < a.count; ++i) {
        Eigen::VectorXd q(w.robot.dof());
        for (int j = 0; j < q.size(); ++j) {
          const double lo = std::isfinite(w.robot.lower[j]) ? w.robot.lower[j] : -M_PI;
          const double hi = std::isfinite(w.robot.upper[j]) ? w.robot.upper[j] : M_PI;
          q[j] = std::uniform_real_distribution<double>(lo, hi)(rng);
        }
        checker.SetConfiguration(q);
        for (const MujocoContact& c : MujocoContactList(*model, q)) {
          const auto it = pair_of.find({c.geom1, c.geom2});
          if (it == pair_of.end()) {
            ++unmatched;  // a pair the planner does not check
            continue;
          }
          ++contacts;
          diff.push_back(std::abs(checker.Distance(it->second).distance - c.dist));
        }
        for (size_t p = 0; p < w.pairs.size(); ++p) {
          double lb = 0;
          const PairDistance capped = checker.Distance(static_cast<int>(p), a.cap, &lb);
          if (!capped.capped) continue;
          ++bounds;
          const double exact = checker.Distance(static_cast<int>(p)).distance;
          violations += lb > exact + 1e-12;
          min_gap = std::min(min_gap, exact - lb);
        }
      }
      const double med = 1e3 * Median(diff);
      const double mx = diff.empty() ? 0 : 1e3 * *std::max_element(diff.begin(), diff.end());
      std::printf("%-8s %-9s %8d %9d %10.4f %10.4f %9d %10d %10.3f\n", robot.c_str(), scene.c_str(),
                  contacts, unmatched, med, mx, bounds, violations,
                  std::isfinite(min_gap) ? 1e3 * min_gap : 0.0);
      out["results"].push_back({{"robot", robot},
                                {"scene", scene},
                                {"contacts", contacts},
                                {"unmatched_contacts", unmatched},
                                {"median_abs_diff_mm", med},
                                {"max_abs_diff_mm", mx},
                                {"capped_pairs", bounds},
                                {"lower_bound_above_distance", violations},
                                {"min_distance_minus_bound_mm", 1e3 * min_gap}});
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
  c->add_option("--json", a->json, "Write the figures to this JSON file");
  return {c, [a] { return RunDistances(*a); }};
}

}  // namespace stylecost
