// Helpers shared by the subcommands (tools/cli/commands.cc, tools/bench/bench_commands.cc).
#pragma once

#include <string>
#include <vector>

#include "core/planning/optimizer.h"

namespace stylecost {

// "ssd" or a cost file (.json): C_style + lambda C_ssd. T > 0: the waypoints the plans will have
// (a featurized cost learned for another T is an InputError naming the file).
WeightedSumCost MakeCost(const std::string& name, const RobotModel& robot, double lambda = 1.0,
                         int T = 0);
double Median(std::vector<double> v);              // NAN when empty
double Quantile(std::vector<double> v, double q);  // nearest rank; NAN when empty

}  // namespace stylecost
