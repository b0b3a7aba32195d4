// A toy cost kind, to show that a kind is one file plus one registry line: C = w * mean hand
// height with w = +magnitude or -magnitude by a vote of the labels (the preferred motion higher
// or lower). Its one option, magnitude, is read from experiment files (toy_height:
// {magnitude: 2}), flags (--toy-height-magnitude) and Python like the shipped kinds' options.
#include "core/style_features.h"
#include "learn/train_config.h"
#include "tests/learn/toys/toys.h"

namespace stylecost::test {
namespace {

class ToyModel final : public LearnedModel {
 public:
  explicit ToyModel(std::shared_ptr<const FeaturizedCost> c) : cost_(std::move(c)) {}
  std::shared_ptr<const Cost> cost() const override { return cost_; }
  double Score(const WaypointStates& s) const override {
    return cost_->weights().dot(cost_->Features(s));
  }
  Eigen::MatrixXd MemberCosts(const std::vector<WaypointStates>& motions) const override {
    Eigen::MatrixXd c(motions.size(), 1);
    for (size_t i = 0; i < motions.size(); ++i) c(i, 0) = Score(motions[i]);
    return c;
  }
  int T() const override { return cost_->T(); }
  double weight() const { return cost_->weights()[0]; }

 private:
  std::shared_ptr<const FeaturizedCost> cost_;
};

struct ToyOptions {
  double magnitude = 1;  // |w|, per m of mean height
  template <class V>
  void Visit(V& v) {
    v("magnitude", magnitude, Rule::Positive());
  }
};

class ToyHeightKind final : public LearnedCostKind {
 public:
  std::string name() const override { return "toy_height"; }
  std::unique_ptr<KindOptions> MakeOptions() const override {
    return std::make_unique<KindOptionsOf<ToyOptions>>();
  }
  StyleCost Fit(const FitInput& in, FitReport* report) const override {
    FeaturizedCost height(in.robot, {"height"}, Eigen::VectorXd::Ones(1), in.config.T);
    int vote = 0;  // > 0: the preferred motions are the higher ones
    for (const LabeledPair& p : in.pairs) {
      const double d = height.Features(p.a)[0] - height.Features(p.b)[0];
      if (p.choice == Choice::kA) vote += d > 0 ? 1 : -1;
      if (p.choice == Choice::kB) vote += d < 0 ? 1 : -1;
    }
    if (report) report->iterations = 1;
    const double w = in.config.options.Get<ToyOptions>(name()).magnitude;
    StyleCost c = Make(in.config.style, Model(in.robot, vote > 0 ? -w : w, in.config.T));
    c.training["vote"] = vote;
    return c;
  }
  void Save(const StyleCost& c, nlohmann::json* j) const override {
    (*j)["T"] = c.model->T();
    (*j)["toy_weight"] = static_cast<const ToyModel&>(*c.model).weight();
  }
  std::shared_ptr<const LearnedModel> Load(const CostFileFields& f,
                                           std::shared_ptr<const RobotModel> robot) const override {
    if (!f.Get("toy_weight").is_number()) f.Fail("toy_weight", "expected a number");
    return Model(robot, f.Get("toy_weight").get<double>(), f.Get("T").get<int>());
  }

 private:
  static std::shared_ptr<const LearnedModel> Model(std::shared_ptr<const RobotModel> robot,
                                                   double w, int T) {
    return std::make_shared<ToyModel>(std::make_shared<FeaturizedCost>(
        robot, std::vector<std::string>{"height"}, Eigen::VectorXd::Constant(1, w), T));
  }
};

}  // namespace

std::shared_ptr<const LearnedCostKind> MakeToyHeightKind() {
  return std::make_shared<ToyHeightKind>();
}

}  // namespace stylecost::test
