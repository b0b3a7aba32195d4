#include "learn/cost_kind.h"

#include <mutex>
#include <stdexcept>

#include "core/error.h"
#include "learn/kinds/featurized.h"
#include "learn/kinds/neural.h"
#include "learn/kinds/trajectory.h"

namespace stylecost {
namespace {

struct Registry {
  std::mutex mu;
  std::vector<std::shared_ptr<const LearnedCostKind>> kinds;
};

Registry& Kinds() {
  static Registry* r = [] {
    auto* reg = new Registry;
    // The built-in kinds, one line each.
    reg->kinds.push_back(MakeFeaturizedKind());
    reg->kinds.push_back(MakeNeuralKind());
    reg->kinds.push_back(MakeTrajectoryKind());
    return reg;
  }();
  return *r;
}

}  // namespace

std::string StyleCost::kind_name() const { return kind ? kind->name() : ""; }

std::shared_ptr<const Cost> StyleCost::cost() const {
  if (!model) throw std::logic_error("StyleCost: empty");
  return model->cost();
}

double StyleCost::Score(const WaypointStates& s) const {
  if (!model) throw std::logic_error("StyleCost: empty");
  return model->Score(s);
}

const nlohmann::json& CostFileFields::Get(const char* key) const {
  if (!Has(key)) throw InputError(path_ + ": missing field '" + key + "'");
  return j_.at(key);
}

Eigen::VectorXd CostFileFields::Numbers(const char* key) const {
  const auto& v = Get(key);
  if (!v.is_array()) Fail(key, "expected an array of numbers");
  Eigen::VectorXd out(v.size());
  for (size_t i = 0; i < v.size(); ++i) {
    if (!v[i].is_number())
      Fail(std::string(key) + "[" + std::to_string(i) + "]", "expected a number");
    out[i] = v[i].get<double>();
  }
  return out;
}

void CostFileFields::Fail(const std::string& field, const std::string& what) const {
  throw InputError(path_ + ": " + field + ": " + what);
}

std::string LearnedCostKind::Validate(const TrainConfig&, bool) const { return ""; }

std::shared_ptr<const LearnedModel> LearnedCostKind::PriorMembers(const TrainConfig&,
                                                                  std::shared_ptr<const RobotModel>,
                                                                  uint64_t) const {
  return nullptr;
}

std::shared_ptr<const LearnedModel> LearnedCostKind::Committee(const FitInput&,
                                                               const StyleCost& current) const {
  return current.model;
}

double LearnedCostKind::Lapse(const TrainConfig&) const { return 0; }

StyleCost LearnedCostKind::Make(std::string style,
                                std::shared_ptr<const LearnedModel> model) const {
  StyleCost c;
  c.style = std::move(style);
  c.kind = this;
  c.model = std::move(model);
  return c;
}

const LearnedCostKind* FindCostKind(const std::string& name) {
  Registry& r = Kinds();
  std::lock_guard<std::mutex> lock(r.mu);
  for (const auto& k : r.kinds) {
    if (k->name() == name) return k.get();
    for (const auto& a : k->aliases())
      if (a == name) return k.get();
  }
  return nullptr;
}

std::vector<const LearnedCostKind*> CostKinds() {
  Registry& r = Kinds();
  std::lock_guard<std::mutex> lock(r.mu);
  std::vector<const LearnedCostKind*> out;
  for (const auto& k : r.kinds) out.push_back(k.get());
  return out;
}

std::vector<std::string> CostKindNames() {
  std::vector<std::string> out;
  for (const auto* k : CostKinds()) out.push_back(k->name());
  return out;
}

std::vector<std::string> CostKindChoices() {
  std::vector<std::string> out;
  for (const auto* k : CostKinds()) {
    out.push_back(k->name());
    for (const auto& a : k->aliases()) out.push_back(a);
  }
  return out;
}

std::string CostKindList() {
  std::string s;
  for (const auto& n : CostKindNames()) s += (s.empty() ? "" : ", ") + n;
  return s;
}

void RegisterCostKind(std::shared_ptr<const LearnedCostKind> kind) {
  if (!kind || kind->name().empty() || kind->name() == "ssd")
    throw std::invalid_argument("RegisterCostKind: a kind needs a name other than ssd");
  if (FindCostKind(kind->name()))
    throw std::invalid_argument("RegisterCostKind: '" + kind->name() + "' is taken");
  Registry& r = Kinds();
  std::lock_guard<std::mutex> lock(r.mu);
  r.kinds.push_back(std::move(kind));
}

}  // namespace stylecost
