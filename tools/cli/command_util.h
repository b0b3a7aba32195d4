// Helpers shared by the subcommands (tools/cli/commands.cc, tools/bench/bench_commands.cc).
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/planning/optimizer.h"
#include "core/trajectory_io.h"
#include "learn/cost_kind.h"
#include "tasks/task.h"

namespace stylecost {
class MujocoModel;
}

namespace stylecost {

// "ssd" or a cost file (.json): C_style + lambda C_ssd. T > 0: the waypoints the plans will have
// (a featurized cost learned for another T is an InputError naming the file).
WeightedSumCost MakeCost(const std::string& name, const RobotModel& robot, double lambda = 1.0,
                         int T = 0);

// A blend of learned costs, C = sum_i a_i C_i + lambda C_ssd, from "FILE.json[:a]" specs (a >= 0,
// default 1); {"ssd"} is SSD alone. One cost file keeps the term name "style" (as MakeCost);
// several are named by their styles ("happy", "hesitant"; "happy_2" for a second happy).
// InputError naming `flag` and the spec for a bad weight, a missing file or a T that does not fit.
// A spec FILE.yaml is a blend file (ReadBlendFile): its costs join the others and its lambda,
// when it has one, replaces `lambda` (CostBlend::lambda says which was used).
struct CostBlend {
  WeightedSumCost cost;
  double lambda = 1;                               // SSD's weight in `cost`
  nlohmann::json files = nlohmann::json::array();  // [{"file", "style", "weight", "term"}]
  std::vector<StyleCost> styles;                   // as files, for a blend with other weights
};
CostBlend MakeCostBlend(const std::vector<std::string>& specs, const RobotModel& robot,
                        double lambda = 1.0, int T = 0, const std::string& flag = "--cost");
// A blend file (YAML), what `stylecost studio` exports beside a motion:
//   lambda: 2                      # SSD's weight (optional)
//   costs:                         # at least one; files relative to the blend file
//     - {file: happy.cost.json, weight: 0.7}
//     - {file: hesitant.cost.json, weight: 0.3}
// InputError "file:line: key: what was expected".
struct BlendFile {
  std::vector<std::pair<std::string, double>> costs;  // resolved path, weight >= 0
  std::optional<double> lambda;
};
BlendFile ReadBlendFile(const std::string& path);
// files: CostBlend::files' form [{file, weight, ...}]; paths are written relative to the blend
// file's folder when they are inside it, else absolute. Atomic.
void WriteBlendFile(const std::string& path, const nlohmann::json& files, double lambda);

// A planned motion as a trajectory file (path: where it will be written, for the relative scene
// and robot references), with the provenance `stylecost plan` records: task, scene, robot,
// instance, cost (and its files and lambda for learned costs), seed and the solve's result.
TrajectoryFile PlannedFile(const Task& task, const MujocoModel& model, const Instance& inst,
                           const WeightedSumCost& cost, const nlohmann::json& files, double lambda,
                           uint64_t seed, const SolveResult& r, const Trajectory& traj,
                           const std::string& path);

double Median(std::vector<double> v);              // NAN when empty
double Quantile(std::vector<double> v, double q);  // nearest rank; NAN when empty

}  // namespace stylecost
