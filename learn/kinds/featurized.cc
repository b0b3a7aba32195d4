#include "learn/kinds/featurized.h"

#include <cmath>
#include <cstdio>
#include <random>

#include "core/error.h"
#include "core/trajectory.h"
#include "learn/posterior.h"
#include "learn/train_config.h"

namespace stylecost {

// The largest |weight| a cost file may give a feature.
constexpr double kMaxCostWeight = 1e6;
namespace {

class FeaturizedKind final : public LearnedCostKind {
 public:
  std::string name() const override { return "featurized"; }
  // The label-efficiency benchmark's better one (learn/README.md).
  std::string default_strategy() const override { return "information_gain"; }
  std::string strategy_key() const override { return "strategy"; }  // queries.strategy
  std::unique_ptr<KindOptions> MakeOptions() const override {
    return std::make_unique<KindOptionsOf<FeaturizedConfig>>();
  }

  std::string Validate(const TrainConfig& o, bool) const override {
    for (size_t i = 0; i < o.features.size(); ++i) {
      try {
        MakeFeature(o.features[i]);
      } catch (const InputError& e) {
        return "features[" + std::to_string(i) + "]: " + e.what();
      }
    }
    return "";
  }

  StyleCost Fit(const FitInput& in, FitReport* report) const override {
    const TrainConfig& o = in.config;
    const std::vector<std::string> feats = o.Features();
    const int n = FeatureDimension(feats, o.T);
    FeaturizedCost probe(in.robot, feats, Eigen::VectorXd::Zero(n), o.T);
    std::vector<Eigen::VectorXd> pa, pb, dphi;
    std::vector<Choice> ch;
    for (const LabeledPair& p : in.pairs) {
      pa.push_back(probe.Features(p.a));
      pb.push_back(probe.Features(p.b));
      dphi.push_back(pb.back() - pa.back());
      ch.push_back(p.choice);
    }
    const PosteriorOptions& po = FeaturizedOptions(o).posterior;
    const bool map_estimate = FeaturizedOptions(o).estimate == "map";
    const double prior = PriorSigma(po, n);
    const Eigen::VectorXd map =
        FitLinear(pa, pb, ch, 1 / (static_cast<double>(in.pairs.size()) * prior * prior), report);
    const LinearPosterior post = SampleLinearPosterior(dphi, ch, n, po, in.seed);
    // The cost is a unit vector (like the paper's w_happy and w_sad) so that lambda sets the
    // trade-off with SSD: the posterior's mean direction, or the MAP's. ||MAP|| is the
    // preference model's temperature, kept in the file.
    const double norm = map.norm();
    const Eigen::VectorXd w =
        map_estimate ? (norm > 0 ? Eigen::VectorXd(map / norm) : map) : post.MeanDirection();
    auto cost = std::make_shared<FeaturizedCost>(in.robot, feats, w, o.T);
    StyleCost c = Make(
        o.style, std::make_shared<FeaturizedModel>(cost, post.samples, post.DirectionSpread()));
    c.training["bt_scale"] = norm;
    c.training["posterior"] = {{"estimate", map_estimate ? "map" : "mean"},
                               {"prior_norm", po.prior_norm},
                               {"lapse", po.lapse},
                               {"samples", post.samples.cols()},
                               {"acceptance", post.acceptance},
                               {"map", ToStdVector(map)},
                               {"mean_direction", ToStdVector(post.MeanDirection())},
                               {"direction_sd", ToStdVector(post.DirectionSpread())},
                               {"weight_labels", cost->WeightLabels()}};
    return c;
  }

  // Before the first labels: samples of the prior.
  std::shared_ptr<const LearnedModel> PriorMembers(const TrainConfig& o,
                                                   std::shared_ptr<const RobotModel> robot,
                                                   uint64_t seed) const override {
    const std::vector<std::string> feats = o.Features();
    const int k = FeatureDimension(feats, o.T);
    auto zero = std::make_shared<FeaturizedCost>(robot, feats, Eigen::VectorXd::Zero(k), o.T);
    return std::make_shared<FeaturizedModel>(
        zero, SampleLinearPosterior({}, {}, k, FeaturizedOptions(o).posterior, seed).samples);
  }

  // MAP fits on bootstrap resamples of the labels (at least 8 members), in the place of the
  // posterior samples.
  std::shared_ptr<const LearnedModel> Committee(const FitInput& in,
                                                const StyleCost& current) const override {
    const auto& model = static_cast<const FeaturizedModel&>(*current.model);
    const FeaturizedCost& f = model.featurized();
    const int members = std::max(8, in.config.ensemble);
    std::vector<Eigen::VectorXd> pa, pb;
    for (const LabeledPair& p : in.pairs) {
      pa.push_back(f.Features(p.a));
      pb.push_back(f.Features(p.b));
    }
    const double sigma = PriorSigma(FeaturizedOptions(in.config).posterior, f.num_weights());
    std::mt19937_64 rng(in.seed);
    std::uniform_int_distribution<size_t> pick(0, in.pairs.size() - 1);
    Eigen::MatrixXd samples(f.num_weights(), members);
    for (int m = 0; m < members; ++m) {
      std::vector<Eigen::VectorXd> a, b;
      std::vector<Choice> ch;
      for (size_t i = 0; i < in.pairs.size(); ++i) {
        const size_t k = pick(rng);
        a.push_back(pa[k]);
        b.push_back(pb[k]);
        ch.push_back(in.pairs[k].choice);
      }
      samples.col(m) = FitLinear(a, b, ch, 1 / (in.pairs.size() * sigma * sigma), nullptr);
    }
    return std::make_shared<FeaturizedModel>(
        std::static_pointer_cast<const FeaturizedCost>(model.cost()), samples,
        model.WeightSpread());
  }

  double Lapse(const TrainConfig& o) const override { return FeaturizedOptions(o).posterior.lapse; }

  void Save(const StyleCost& c, nlohmann::json* j) const override {
    const FeaturizedCost& f = static_cast<const FeaturizedModel&>(*c.model).featurized();
    (*j)["T"] = f.T();
    (*j)["features"] = f.feature_names();
    (*j)["weights"] = ToStdVector(f.weights());
    (*j)["weight_labels"] = f.WeightLabels();
  }

  std::shared_ptr<const LearnedModel> Load(const CostFileFields& in,
                                           std::shared_ptr<const RobotModel> robot) const override {
    const auto& T = in.Get("T");
    if (!T.is_number_integer() || T.get<long long>() < 3 || T.get<long long>() > kMaxWaypoints)
      in.Fail("T", "expected an integer in [3, " + std::to_string(kMaxWaypoints) + "]");
    const auto& f = in.Get("features");
    if (!f.is_array()) in.Fail("features", "expected an array of feature names");
    std::vector<std::string> feats;
    for (size_t i = 0; i < f.size(); ++i) {
      if (!f[i].is_string()) in.Fail("features", "expected an array of feature names");
      feats.push_back(f[i].get<std::string>());
      try {
        MakeFeature(feats.back());
      } catch (const InputError& e) {
        in.Fail("features[" + std::to_string(i) + "]", e.what());
      }
    }
    const Eigen::VectorXd w = in.Numbers("weights");
    const int n = FeatureDimension(feats, T.get<int>());
    if (w.size() != n)
      in.Fail("weights", "expected " + std::to_string(n) +
                             " weights (the features' values at T = " +
                             std::to_string(T.get<int>()) + "), got " + std::to_string(w.size()));
    // Learned weights are O(1) to O(100) (the posterior's prior has norm 5); 1e308 would only
    // overflow the cost inside Ipopt.
    for (int i = 0; i < w.size(); ++i)
      if (!(std::abs(w[i]) <= kMaxCostWeight)) {
        char got[32];
        std::snprintf(got, sizeof got, "%g", w[i]);
        in.Fail("weights[" + std::to_string(i) + "]",
                std::string("expected a finite weight with |w| <= 1e6, got ") + got);
      }
    auto cost = std::make_shared<FeaturizedCost>(robot, feats, w, T.get<int>());
    Eigen::VectorXd spread;
    if (in.Has("training")) {
      const auto& t = in.Get("training");
      if (t.is_object() && t.contains("posterior") && t["posterior"].is_object() &&
          t["posterior"].contains("direction_sd") && t["posterior"]["direction_sd"].is_array()) {
        const auto& sd = t["posterior"]["direction_sd"];
        spread.resize(sd.size());
        for (size_t i = 0; i < sd.size(); ++i)
          spread[i] = sd[i].is_number() ? sd[i].get<double>() : std::nan("");
      }
    }
    return std::make_shared<FeaturizedModel>(cost, Eigen::MatrixXd(), spread);
  }
};

}  // namespace

FeaturizedModel::FeaturizedModel(std::shared_ptr<const FeaturizedCost> cost,
                                 Eigen::MatrixXd samples, Eigen::VectorXd spread)
    : cost_(std::move(cost)), samples_(std::move(samples)), spread_(std::move(spread)) {}

double FeaturizedModel::Score(const WaypointStates& s) const {
  return cost_->weights().dot(cost_->Features(s));
}

Eigen::MatrixXd FeaturizedModel::MemberCosts(const std::vector<WaypointStates>& motions) const {
  const int n = static_cast<int>(motions.size());
  Eigen::MatrixXd phi(cost_->num_weights(), n);
  for (int i = 0; i < n; ++i) phi.col(i) = cost_->Features(motions[i]);
  if (samples_.size() == 0)  // no posterior: the cost itself is the one member
    return phi.transpose() * cost_->weights();
  return phi.transpose() * samples_;
}

std::optional<NamedWeights> FeaturizedModel::Weights() const {
  return NamedWeights{cost_->feature_names(), cost_->WeightLabels(), cost_->weights()};
}

FeaturizedConfig& FeaturizedOptions(TrainConfig& c) {
  return c.options.Get<FeaturizedConfig>("featurized");
}

const FeaturizedConfig& FeaturizedOptions(const TrainConfig& c) {
  return c.options.Get<FeaturizedConfig>("featurized");
}

std::shared_ptr<const LearnedCostKind> MakeFeaturizedKind() {
  return std::make_shared<FeaturizedKind>();
}

const FeaturizedModel* AsFeaturized(const StyleCost& c) {
  return dynamic_cast<const FeaturizedModel*>(c.model.get());
}

StyleCost MakeFeaturizedStyleCost(const std::string& style,
                                  std::shared_ptr<const FeaturizedCost> cost) {
  return FindCostKind("featurized")->Make(style, std::make_shared<FeaturizedModel>(cost));
}

}  // namespace stylecost
