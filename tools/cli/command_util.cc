#include "tools/cli/command_util.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "core/error.h"
#include "learn/query_pool.h"
#include "learn/style_cost.h"

namespace fs = std::filesystem;

namespace stylecost {

namespace {

// A cost file's style cost, checked against the plan's T.
StyleCost LoadForPlan(const std::string& path, const RobotModel& robot, int T) {
  StyleCost style = LoadStyleCost(path, std::make_shared<RobotModel>(robot));
  const int learned_T = style.model->T();  // 0: any
  if (T > 0 && learned_T > 0 && learned_T != T)
    throw InputError(path + ": T: the " + style.kind_name() + " cost was learned for T = " +
                     std::to_string(learned_T) + " waypoints, but the plan has " +
                     std::to_string(T) + " (give --T " + std::to_string(learned_T) +
                     ", or learn the cost with --T " + std::to_string(T) + ")");
  return style;
}

}  // namespace

WeightedSumCost MakeCost(const std::string& name, const RobotModel& robot, double lambda, int T) {
  return MakeCostBlend({name}, robot, lambda, T).cost;
}

CostBlend MakeCostBlend(const std::vector<std::string>& specs, const RobotModel& robot,
                        double lambda, int T, const std::string& flag) {
  CostBlend b;
  if (specs.empty() || (specs.size() == 1 && specs[0] == "ssd")) {
    b.cost = PlanningCost(nullptr, 1.0);
    return b;
  }
  std::vector<std::pair<std::string, double>> parsed;  // file, weight
  for (const std::string& spec : specs) {
    std::string file = spec;
    double weight = 1;
    const size_t colon = spec.rfind(':');
    if (colon != std::string::npos && fs::path(spec.substr(0, colon)).extension() == ".json") {
      const std::string w = spec.substr(colon + 1);
      char* end = nullptr;
      weight = std::strtod(w.c_str(), &end);
      if (w.empty() || *end != '\0' || !std::isfinite(weight) || weight < 0)
        throw InputError(flag + ": " + spec +
                         ": expected FILE.json:WEIGHT with a weight >= 0, got '" + w + "'");
      file = spec.substr(0, colon);
    }
    if (file == "ssd")
      throw InputError(flag +
                       ": ssd is the base term (its weight is --lambda); give only cost "
                       "files beside it");
    if (fs::path(file).extension() != ".json")
      throw InputError(flag + ": unknown cost '" + spec +
                       "' (expected ssd, or cost files FILE.json[:WEIGHT])");
    parsed.push_back({file, weight});
  }
  std::vector<StyleCost> styles;
  for (const auto& fw : parsed) styles.push_back(LoadForPlan(fw.first, robot, T));
  std::vector<std::pair<const StyleCost*, double>> blend;
  for (size_t i = 0; i < styles.size(); ++i) blend.push_back({&styles[i], parsed[i].second});
  std::vector<std::string> terms;
  b.cost = BlendedCost(blend, lambda, &terms);
  for (size_t i = 0; i < styles.size(); ++i)
    b.files.push_back({{"file", parsed[i].first},
                       {"style", styles[i].style},
                       {"weight", parsed[i].second},
                       {"term", terms[i]}});
  return b;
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
