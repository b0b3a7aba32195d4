#include "learn/kinds/neural.h"

#include <optional>
#include <random>

#include "core/error.h"
#include "learn/pretrain.h"
#include "learn/train_config.h"

namespace stylecost {
namespace {

class NeuralKind final : public LearnedCostKind {
 public:
  std::string name() const override { return "neural"; }
  std::vector<std::string> aliases() const override { return {"nn"}; }
  std::unique_ptr<KindOptions> MakeOptions() const override {
    return std::make_unique<KindOptionsOf<NeuralTrainOptions>>();
  }

  std::string Validate(const TrainConfig& o, bool active) const override {
    if (active && o.ensemble < 2)
      return "ensemble: " + o.StrategyName() +
             " queries for the neural cost need an ensemble of at least 2 networks, got " +
             std::to_string(o.ensemble);
    // A body that cannot be used fails now, not after the first batch's labels.
    const NeuralTrainOptions& n = NeuralOptions(o);
    if (!n.pretrained.empty()) {
      NeuralBody body;
      try {
        body = ReadNeuralBody(n.pretrained);
      } catch (const InputError& e) {
        return std::string("neural.pretrained: ") + e.what();
      }
      if (const std::string e = BodyMismatch(body, n); !e.empty())
        return "neural.pretrained: " + n.pretrained + ": " + e;
    }
    return "";
  }

  // Members after the first learn from bootstrap resamples of the pairs.
  StyleCost Fit(const FitInput& in, FitReport* report) const override {
    const TrainConfig& o = in.config;
    const int members = std::max(1, o.ensemble);
    std::mt19937_64 boot(in.seed);
    FitReport first;
    std::optional<NeuralBody> body;
    if (!NeuralOptions(o).pretrained.empty()) body = ReadNeuralBody(NeuralOptions(o).pretrained);
    std::vector<std::shared_ptr<const NeuralCost>> nets;
    for (int m = 0; m < members; ++m) {
      NeuralTrainOptions nn = NeuralOptions(o);
      nn.seed = o.model_seed + 7919ULL * m;
      std::vector<LabeledPair> sample = in.pairs;
      if (m > 0) {
        std::uniform_int_distribution<size_t> pick(0, in.pairs.size() - 1);
        for (auto& p : sample) p = in.pairs[pick(boot)];
      }
      FitReport r;
      nets.push_back(
          std::make_shared<NeuralCost>(body ? FitNeuralFrom(*body, in.robot, sample, nn, &r)
                                            : FitNeural(in.robot, sample, nn, &r)));
      if (m == 0) first = r;
    }
    if (report) *report = first;
    StyleCost c = Make(o.style, std::make_shared<NeuralModel>(nets.front(), nets));
    if (members > 1) c.training["ensemble"] = members;
    if (body)
      c.training["pretrained"] = {{"body", NeuralOptions(o).pretrained},
                                  {"styles", body->styles},
                                  {"fine_tune", NeuralOptions(o).fine_tune}};
    return c;
  }

  void Save(const StyleCost& c, nlohmann::json* j) const override {
    const NeuralCost& n = static_cast<const NeuralModel&>(*c.model).neural();
    const Mlp& m = n.mlp();
    (*j)["layers"] = m.sizes();
    (*j)["activation"] = "tanh";
    (*j)["params"] = ToStdVector(m.params());
    (*j)["input_mean"] = ToStdVector(n.input_mean());
    (*j)["input_scale"] = ToStdVector(n.input_scale());
    (*j)["output_scale"] = n.output_scale();
    (*j)["inputs"] = std::string("x[t], x[t-1], t/(T-1), ee position (m), ee pointing direction") +
                     (n.motion() ? ", motion context (core/motion_context.h)" : "");
    (*j)["input_set"] = n.motion() ? "motion" : "paper";
  }

  std::shared_ptr<const LearnedModel> Load(const CostFileFields& in,
                                           std::shared_ptr<const RobotModel> robot) const override {
    const auto& l = in.Get("layers");
    if (!l.is_array()) in.Fail("layers", "expected an array of layer sizes");
    std::vector<int> sizes;
    for (const auto& n : l) {
      if (!n.is_number_integer() || n.get<long long>() < 1 || n.get<long long>() > 10000)
        in.Fail("layers", "expected an array of layer sizes from 1 to 10000");
      sizes.push_back(n.get<int>());
    }
    Mlp mlp(sizes, 0);
    const Eigen::VectorXd p = in.Numbers("params");
    if (p.size() != mlp.num_params())
      in.Fail("params", "expected " + std::to_string(mlp.num_params()) + " parameters for layers " +
                            l.dump() + ", got " + std::to_string(p.size()));
    mlp.set_params(p);
    const auto& os = in.Get("output_scale");
    if (!os.is_number()) in.Fail("output_scale", "expected a positive number");
    if (in.Has("activation") && in.Get("activation") != "tanh")
      in.Fail("activation",
              "expected \"tanh\" (the hidden layers' activation; the only one "
              "stylecost's networks have), got " +
                  in.Get("activation").dump());
    const Eigen::VectorXd mean = in.Numbers("input_mean"), scale = in.Numbers("input_scale");
    for (const auto& [key, v] :
         {std::pair<const char*, const Eigen::VectorXd*>{"input_mean", &mean},
          {"input_scale", &scale}})
      if (v->size() != sizes.front())
        in.Fail(key, "expected " + std::to_string(sizes.front()) +
                         " values (one per network input, layers[0]), got " +
                         std::to_string(v->size()));
    // Files written before the motion inputs have no input_set: the paper's.
    bool motion = false;
    if (in.Has("input_set")) {
      const auto& is = in.Get("input_set");
      if (!is.is_string() || (is != "paper" && is != "motion"))
        in.Fail("input_set", "expected \"paper\" or \"motion\"");
      motion = is == "motion";
    }
    return std::make_shared<NeuralModel>(
        std::make_shared<NeuralCost>(robot, mlp, mean, scale, os.get<double>(), motion));
  }
};

}  // namespace

NeuralModel::NeuralModel(std::shared_ptr<const NeuralCost> cost,
                         std::vector<std::shared_ptr<const NeuralCost>> members)
    : cost_(std::move(cost)), members_(std::move(members)) {}

Eigen::MatrixXd NeuralModel::MemberCosts(const std::vector<WaypointStates>& motions) const {
  std::vector<std::shared_ptr<const NeuralCost>> members = members_;
  if (members.empty()) members.push_back(cost_);
  const int n = static_cast<int>(motions.size());
  Eigen::MatrixXd out(n, members.size());
  for (size_t m = 0; m < members.size(); ++m)
    for (int i = 0; i < n; ++i)
      out(i, m) = members[m]->Value(motions[i]) / members[m]->output_scale();
  return out;
}

NeuralTrainOptions& NeuralOptions(TrainConfig& c) {
  return c.options.Get<NeuralTrainOptions>("neural");
}

const NeuralTrainOptions& NeuralOptions(const TrainConfig& c) {
  return c.options.Get<NeuralTrainOptions>("neural");
}

std::shared_ptr<const LearnedCostKind> MakeNeuralKind() { return std::make_shared<NeuralKind>(); }

}  // namespace stylecost
