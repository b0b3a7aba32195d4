// A learned style cost (featurized or neural) and its file: format "stylecost.cost", version 1
// (JSON): kind, style, joint names, T (featurized), features and weights, or network sizes,
// parameters and input normalization, plus how it was trained.
#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/neural_cost.h"
#include "core/style_features.h"
#include "sim/executor.h"

namespace stylecost {

// The learned cost types.
enum class CostKind { kFeaturized, kNeural };
const char* ToString(CostKind k);  // "featurized", "neural"
std::optional<CostKind> CostKindFromString(const std::string& s);
inline std::vector<CostKind> EnumValues(CostKind) {
  return {CostKind::kFeaturized, CostKind::kNeural};
}

struct StyleCost {
  std::string style;  // "happy", "sad", "hesitant" or a user's style name
  CostKind kind = CostKind::kFeaturized;
  std::shared_ptr<const FeaturizedCost> featurized;
  std::shared_ptr<const NeuralCost> neural;
  // Featurized: posterior samples of the weights (k x S, unnormalized; not in the file).
  Eigen::MatrixXd weight_samples;
  // Neural: the ensemble the cost was chosen from (its first member is `neural`; not in the file
  // beyond the first).
  std::vector<std::shared_ptr<const NeuralCost>> members;
  nlohmann::json training = nlohmann::json::object();  // labels, seed, fit figures

  std::shared_ptr<const Cost> cost() const;
  // C of some states (from forward kinematics or from a tracked motion).
  double Score(const WaypointStates& s) const;
};

// The states a cost reads from an executed motion: the tracked joints, end-effector positions
// and pointing directions sampled at the waypoint times.
WaypointStates TrackedStates(const TrackedMotion& m, const Eigen::Vector3d& base);

// Default features of the paper's styles: happy and sad [radius, height, orientation]; hesitant
// adds the velocities. Other styles: all four.
std::vector<std::string> DefaultFeatures(const std::string& style);

// Written atomically. Throws InputError on a bad path.
void SaveStyleCost(const std::string& path, const StyleCost& c,
                   const std::vector<std::string>& joint_names);
// Throws InputError naming the file and the field: wrong format or version, unknown kind or
// feature, weights of the wrong size, joint names that differ from the robot's.
StyleCost LoadStyleCost(const std::string& path, std::shared_ptr<const RobotModel> robot);

}  // namespace stylecost
