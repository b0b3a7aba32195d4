#include "tools/cli/command_util.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "core/error.h"
#include "learn/query_pool.h"
#include "learn/style_cost.h"

namespace stylecost {

WeightedSumCost MakeCost(const std::string& name, const RobotModel& robot, double lambda, int T) {
  if (name == "ssd") return PlanningCost(nullptr, 1.0);
  if (std::filesystem::path(name).extension() == ".json") {
    const StyleCost style = LoadStyleCost(name, std::make_shared<RobotModel>(robot));
    const int learned_T = style.model->T();  // 0: any
    if (T > 0 && learned_T > 0 && learned_T != T)
      throw InputError(name + ": T: the " + style.kind_name() + " cost was learned for T = " +
                       std::to_string(learned_T) + " waypoints, but the plan has " +
                       std::to_string(T) + " (give --T " + std::to_string(learned_T) +
                       ", or learn the cost with --T " + std::to_string(T) + ")");
    return PlanningCost(&style, lambda);
  }
  throw InputError("--cost: unknown cost '" + name + "' (expected ssd or a .json cost file)");
}

double Median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(q * (v.size() - 1) + 0.5))];
}

}  // namespace stylecost
