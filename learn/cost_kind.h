// Learned cost kinds: what a style cost is made of (the paper's featurized w^T phi, the neural
// cost, or a kind of your own), behind one interface and a registry (as OMPL's planners or
// Drake's solvers are chosen by id). A kind fits a cost from labelled pairs, gives the members
// that active queries score pools by, and reads and writes its part of a cost file. YAML
// (`costs:`), the CLI's --cost, Python's kind=, the run's file names (STYLE_KIND) and the report
// all take the registry's names.
//
// A new kind is one file (a class deriving from LearnedCostKind, and a LearnedModel) plus one
// line in BuiltinCostKinds() (learn/cost_kind.cc), or RegisterCostKind() at run time.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/config_visitor.h"
#include "core/cost.h"
#include "core/kinematics.h"
#include "core/style_features.h"
#include "learn/preferences.h"

namespace stylecost {

struct TrainConfig;  // learn/train_config.h
class LearnedCostKind;

// Named weights of a cost, for the report and the CLI (featurized: one per feature value).
struct NamedWeights {
  std::vector<std::string> features;  // the feature names the weights belong to
  std::vector<std::string> labels;    // one per weight: "radius", ..., "velocity[3]"
  Eigen::VectorXd values;
};

// What a kind learned: the cost that plans and the members active queries score pools by.
class LearnedModel {
 public:
  virtual ~LearnedModel() = default;
  virtual std::shared_ptr<const Cost> cost() const = 0;
  // C of some states (from forward kinematics or from a tracked motion).
  virtual double Score(const WaypointStates& s) const = 0;
  // The Bradley-Terry cost of each motion under each member (posterior samples, an ensemble's
  // networks, a committee): motions x members, so that
  // P(A preferred | member s) = sigma(C(B, s) - C(A, s)).
  virtual Eigen::MatrixXd MemberCosts(const std::vector<WaypointStates>& motions) const = 0;
  // Waypoints the cost is defined for (0: any T).
  virtual int T() const { return 0; }
  // Weights a person can read (nullopt: none, e.g. a network's parameters).
  virtual std::optional<NamedWeights> Weights() const { return std::nullopt; }
  // How sure the learner is of each weight (sd of the unit-norm posterior samples; empty: not
  // known).
  virtual Eigen::VectorXd WeightSpread() const { return {}; }
};

// A learned style cost: a style, its kind and what the kind learned.
struct StyleCost {
  std::string style;  // "happy", "sad", "hesitant" or a user's style name
  const LearnedCostKind* kind = nullptr;
  std::shared_ptr<const LearnedModel> model;
  nlohmann::json training = nlohmann::json::object();  // labels, seed, fit figures

  std::string kind_name() const;
  std::shared_ptr<const Cost> cost() const;
  double Score(const WaypointStates& s) const;
};

// A vector's entries as a JSON-ready std::vector (the kinds' file fields).
inline std::vector<double> ToStdVector(const Eigen::VectorXd& v) {
  return std::vector<double>(v.data(), v.data() + v.size());
}

// Reads a kind's fields of a cost file, with errors naming the file and the field.
class CostFileFields {
 public:
  CostFileFields(const nlohmann::json& j, std::string path) : j_(j), path_(std::move(path)) {}
  const nlohmann::json& Get(const char* key) const;  // InputError when missing
  Eigen::VectorXd Numbers(const char* key) const;    // an array of numbers
  bool Has(const char* key) const { return j_.is_object() && j_.contains(key); }
  [[noreturn]] void Fail(const std::string& field, const std::string& what) const;
  const std::string& path() const { return path_; }

 private:
  const nlohmann::json& j_;
  std::string path_;
};

// A kind's options: the section of an experiment file named after the kind ("featurized:",
// "neural:"), the CLI's --KIND-... flags and Python's KIND={...}, visited through FieldVisitor.
class KindOptions {
 public:
  virtual ~KindOptions() = default;
  virtual std::unique_ptr<KindOptions> Clone() const = 0;
  virtual void Visit(FieldVisitor& v) = 0;
};
// The options of a kind as a struct T with a template Visit (PosteriorOptions, NeuralTrainOptions).
template <class T>
class KindOptionsOf final : public KindOptions {
 public:
  T value;
  std::unique_ptr<KindOptions> Clone() const override {
    return std::make_unique<KindOptionsOf>(*this);
  }
  void Visit(FieldVisitor& v) override { value.Visit(v); }
};

// The options a kind reads (learn/train_config.h), the pairs and a seed.
struct FitInput {
  const TrainConfig& config;
  std::shared_ptr<const RobotModel> robot;
  const std::vector<LabeledPair>& pairs;
  uint64_t seed = 1;  // the posterior sampler's, the bootstrap's
};

class LearnedCostKind {
 public:
  virtual ~LearnedCostKind() = default;
  virtual std::string name() const = 0;
  // Other names it is found by ("nn" for neural).
  virtual std::vector<std::string> aliases() const { return {}; }
  // The query strategy this kind learns with unless one is named.
  virtual std::string default_strategy() const { return "random"; }
  // The key of an experiment file's queries: section that names this kind's strategy.
  virtual std::string strategy_key() const { return name() + "_strategy"; }
  // Its options with their defaults (nullptr: it has none).
  virtual std::unique_ptr<KindOptions> MakeOptions() const { return nullptr; }
  // What a kind needs of the options beyond their own rules: "field: what was expected" (field
  // a TrainConfig key), or empty. `active`: the strategy scores a pool by members.
  virtual std::string Validate(const TrainConfig& o, bool active) const;

  // Fits a cost to the pairs; fills the report (iterations, loss, training accuracy).
  virtual StyleCost Fit(const FitInput& in, FitReport* report) const = 0;
  // Members to score a pool by before any label (nullptr: none; the loop then asks the paper's
  // pairs of the first instance).
  virtual std::shared_ptr<const LearnedModel> PriorMembers(const TrainConfig& o,
                                                           std::shared_ptr<const RobotModel> robot,
                                                           uint64_t seed) const;
  // A committee for `disagreement` queries (default: the current cost's own members).
  virtual std::shared_ptr<const LearnedModel> Committee(const FitInput& in,
                                                        const StyleCost& current) const;
  // The likelihood's lapse: what an answer tells about the members.
  virtual double Lapse(const TrainConfig& o) const;

  // The kind's fields of a cost file (beside format, version, kind, style, joint_names and
  // training).
  virtual void Save(const StyleCost& c, nlohmann::json* j) const = 0;
  virtual std::shared_ptr<const LearnedModel> Load(
      const CostFileFields& f, std::shared_ptr<const RobotModel> robot) const = 0;

  StyleCost Make(std::string style, std::shared_ptr<const LearnedModel> model) const;
};

// The registry. Names are unique; "ssd" is the baseline, never a kind.
const LearnedCostKind* FindCostKind(const std::string& name);  // or an alias; nullptr: unknown
std::vector<const LearnedCostKind*> CostKinds();               // in registration order
std::vector<std::string> CostKindNames();
std::vector<std::string> CostKindChoices();  // names and aliases, what a user may type
std::string CostKindList();                  // "featurized, neural"
// Adds a kind (a plugin, a test's toy kind). Throws std::invalid_argument for a taken name.
void RegisterCostKind(std::shared_ptr<const LearnedCostKind> kind);

}  // namespace stylecost
