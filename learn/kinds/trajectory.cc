#include "learn/kinds/trajectory.h"

#include <cmath>

#include "learn/train_config.h"

namespace stylecost {
namespace {

class TrajectoryKind final : public LearnedCostKind {
 public:
  std::string name() const override { return "trajectory"; }
  std::string default_strategy() const override { return "information_gain"; }
  std::unique_ptr<KindOptions> MakeOptions() const override {
    return std::make_unique<KindOptionsOf<TrajectoryConfig>>();
  }

  StyleCost Fit(const FitInput& in, FitReport* report) const override {
    const TrainConfig& o = in.config;
    const TrajectoryConfig& tc = TrajectoryOptions(o);
    const int k = kNumMotionDescriptors;
    // Centred on the labelled motions, in the descriptors' fixed units
    // (MotionDescriptorScales).
    std::vector<Eigen::VectorXd> ra, rb;
    Eigen::VectorXd mean = Eigen::VectorXd::Zero(k);
    for (const LabeledPair& p : in.pairs) {
      ra.push_back(MotionDescriptors(p.a));
      rb.push_back(MotionDescriptors(p.b));
      mean += ra.back() + rb.back();
    }
    mean /= 2.0 * in.pairs.size();
    const Eigen::VectorXd scale = MotionDescriptorScales();
    std::vector<Eigen::VectorXd> pa, pb, dphi;
    std::vector<Choice> ch;
    for (size_t i = 0; i < in.pairs.size(); ++i) {
      pa.push_back(StandardizedDescriptors(ra[i], mean, scale));
      pb.push_back(StandardizedDescriptors(rb[i], mean, scale));
      dphi.push_back(pb.back() - pa.back());
      ch.push_back(in.pairs[i].choice);
    }
    const double prior = PriorSigma(tc.posterior, k);
    const Eigen::VectorXd map =
        FitLinear(pa, pb, ch, 1 / (static_cast<double>(in.pairs.size()) * prior * prior), report);
    const LinearPosterior post = SampleLinearPosterior(dphi, ch, k, tc.posterior, in.seed);
    const double norm = map.norm();
    const Eigen::VectorXd w = tc.estimate == "map" ? (norm > 0 ? Eigen::VectorXd(map / norm) : map)
                                                   : post.MeanDirection();
    auto cost = std::make_shared<MotionDescriptorCost>(in.robot, w, mean, scale);
    if (report) {
      report->accuracy =
          PreferenceAccuracy([&](const WaypointStates& s) { return cost->Value(s); }, in.pairs);
    }
    StyleCost c = Make(
        o.style, std::make_shared<TrajectoryModel>(cost, post.samples, post.DirectionSpread()));
    c.training["bt_scale"] = norm;
    c.training["posterior"] = {{"estimate", tc.estimate},
                               {"prior_norm", tc.posterior.prior_norm},
                               {"lapse", tc.posterior.lapse},
                               {"samples", post.samples.cols()},
                               {"acceptance", post.acceptance},
                               {"map", ToStdVector(map)},
                               {"mean_direction", ToStdVector(post.MeanDirection())},
                               {"direction_sd", ToStdVector(post.DirectionSpread())},
                               {"weight_labels", MotionDescriptorNames()}};
    return c;
  }

  double Lapse(const TrainConfig& o) const override { return TrajectoryOptions(o).posterior.lapse; }

  void Save(const StyleCost& c, nlohmann::json* j) const override {
    const MotionDescriptorCost& d = static_cast<const TrajectoryModel&>(*c.model).descriptors();
    (*j)["descriptors"] = MotionDescriptorNames();
    (*j)["weights"] = ToStdVector(d.weights());
    (*j)["descriptor_mean"] = ToStdVector(d.mean());
    (*j)["descriptor_scale"] = ToStdVector(d.scale());
  }

  std::shared_ptr<const LearnedModel> Load(const CostFileFields& in,
                                           std::shared_ptr<const RobotModel> robot) const override {
    const auto& names = in.Get("descriptors");
    if (names != nlohmann::json(MotionDescriptorNames()))
      in.Fail("descriptors", "expected this version's descriptors " +
                                 nlohmann::json(MotionDescriptorNames()).dump());
    const Eigen::VectorXd w = in.Numbers("weights"), m = in.Numbers("descriptor_mean"),
                          s = in.Numbers("descriptor_scale");
    const char* key = w.size() != kNumMotionDescriptors   ? "weights"
                      : m.size() != kNumMotionDescriptors ? "descriptor_mean"
                      : s.size() != kNumMotionDescriptors ? "descriptor_scale"
                                                          : nullptr;
    if (key) in.Fail(key, "expected " + std::to_string(kNumMotionDescriptors) + " numbers");
    if (!(s.array() > 0).all()) in.Fail("descriptor_scale", "expected positive numbers");
    return std::make_shared<TrajectoryModel>(
        std::make_shared<MotionDescriptorCost>(robot, w, m, s));
  }
};

}  // namespace

TrajectoryModel::TrajectoryModel(std::shared_ptr<const MotionDescriptorCost> cost,
                                 Eigen::MatrixXd samples, Eigen::VectorXd spread)
    : cost_(std::move(cost)), samples_(std::move(samples)), spread_(std::move(spread)) {}

Eigen::MatrixXd TrajectoryModel::MemberCosts(const std::vector<WaypointStates>& motions) const {
  const int n = static_cast<int>(motions.size());
  Eigen::MatrixXd psi(kNumMotionDescriptors, n);
  for (int i = 0; i < n; ++i) psi.col(i) = cost_->Standardized(motions[i]);
  if (samples_.size() == 0) return psi.transpose() * cost_->weights();
  return psi.transpose() * samples_;
}

std::optional<NamedWeights> TrajectoryModel::Weights() const {
  return NamedWeights{MotionDescriptorNames(), MotionDescriptorNames(), cost_->weights()};
}

TrajectoryConfig& TrajectoryOptions(TrainConfig& c) {
  return c.options.Get<TrajectoryConfig>("trajectory");
}

const TrajectoryConfig& TrajectoryOptions(const TrainConfig& c) {
  return c.options.Get<TrajectoryConfig>("trajectory");
}

std::shared_ptr<const LearnedCostKind> MakeTrajectoryKind() {
  return std::make_shared<TrajectoryKind>();
}

}  // namespace stylecost
