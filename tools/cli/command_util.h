// Helpers shared by the subcommands (tools/cli/commands.cc, tools/bench/bench_commands.cc).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/planning/optimizer.h"

namespace stylecost {

// "ssd" or a cost file (.json): C_style + lambda C_ssd. T > 0: the waypoints the plans will have
// (a featurized cost learned for another T is an InputError naming the file).
WeightedSumCost MakeCost(const std::string& name, const RobotModel& robot, double lambda = 1.0,
                         int T = 0);

// A blend of learned costs, C = sum_i a_i C_i + lambda C_ssd, from "FILE.json[:a]" specs (a >= 0,
// default 1); {"ssd"} is SSD alone. One cost file keeps the term name "style" (as MakeCost);
// several are named by their styles ("happy", "hesitant"; "happy_2" for a second happy).
// InputError naming `flag` and the spec for a bad weight, a missing file or a T that does not fit.
struct CostBlend {
  WeightedSumCost cost;
  nlohmann::json files = nlohmann::json::array();  // [{"file", "style", "weight", "term"}]
};
CostBlend MakeCostBlend(const std::vector<std::string>& specs, const RobotModel& robot,
                        double lambda = 1.0, int T = 0, const std::string& flag = "--cost");
double Median(std::vector<double> v);              // NAN when empty
double Quantile(std::vector<double> v, double q);  // nearest rank; NAN when empty

}  // namespace stylecost
