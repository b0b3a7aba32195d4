// Active learning: the featurized posterior, information-gain batches, ensemble disagreement,
// the linear ground-truth rater and the strategies in the learning loop.
#include <catch2/catch.hpp>
#include <filesystem>

#include "core/error.h"
#include "learn/kinds/featurized.h"
#include "learn/linear_rater.h"
#include "learn/posterior.h"
#include "learn/query_selection.h"
#include "learn/trainer.h"
#include "tests/test_util.h"

using namespace stylecost;
namespace fs = std::filesystem;

namespace {

// n labelled feature differences of a Bradley-Terry model with weights `w`.
void Draw(const Eigen::VectorXd& w, int n, std::mt19937_64* rng, std::vector<Eigen::VectorXd>* d,
          std::vector<Choice>* ch) {
  std::normal_distribution<double> g(0, 1);
  std::uniform_real_distribution<double> u(0, 1);
  for (int i = 0; i < n; ++i) {
    Eigen::VectorXd x(w.size());
    for (int j = 0; j < w.size(); ++j) x[j] = 0.05 * g(*rng);
    const double pa = 1 / (1 + std::exp(-w.dot(x)));
    d->push_back(x);
    ch->push_back(u(*rng) < pa ? Choice::kA : Choice::kB);
  }
}

}  // namespace

TEST_CASE("The posterior sampler recovers known weights from many labels, reproducibly") {
  std::mt19937_64 rng(3);
  const Eigen::VectorXd truth = 60 * Eigen::Vector4d(0.5, -0.7, 0.1, 0.5).normalized();
  std::vector<Eigen::VectorXd> d;
  std::vector<Choice> ch;
  Draw(truth, 3000, &rng, &d, &ch);
  PosteriorOptions o;
  o.prior_norm = 200;  // sd 100 per weight
  const LinearPosterior p = SampleLinearPosterior(d, ch, 4, o, 11);
  CHECK(Cosine(p.MeanDirection(), truth) > 0.995);
  CHECK(p.MeanCosine(truth) > 0.99);
  CHECK((p.samples.rowwise().mean() - truth).norm() < 0.15 * truth.norm());
  CHECK(p.acceptance > 0.1);
  CHECK(p.acceptance < 0.7);
  // Few labels: the posterior is wide; many: narrow.
  const LinearPosterior few =
      SampleLinearPosterior({d.begin(), d.begin() + 10}, {ch.begin(), ch.begin() + 10}, 4, o, 11);
  CHECK(few.DirectionSpread().norm() > 3 * p.DirectionSpread().norm());
  // The same labels and seed give the same samples; another seed other samples.
  CHECK(SampleLinearPosterior(d, ch, 4, o, 11).samples == p.samples);
  CHECK(SampleLinearPosterior(d, ch, 4, o, 12).samples != p.samples);
  // The lapse bounds what one confidently wrong answer costs: log(lapse / 2).
  Eigen::MatrixXd D1(1, 1);
  D1(0, 0) = 1;
  const Eigen::VectorXd wrong = Eigen::VectorXd::Constant(1, -1e4), y1 = Eigen::VectorXd::Ones(1);
  CHECK(LogPosterior(wrong, D1, y1, 1e9, 0.1) == Approx(std::log(0.05)).epsilon(1e-6));
  CHECK(LogPosterior(wrong, D1, y1, 1e9, 0) == Approx(-1e4).epsilon(1e-6));
  CHECK(LogPosterior(-wrong, D1, y1, 1e9, 0.1) == Approx(std::log(0.95)).epsilon(1e-6));
  // No labels: prior draws with the prior's spread.
  const LinearPosterior prior = SampleLinearPosterior({}, {}, 4, o, 1);
  const double sd = std::sqrt(prior.samples.array().square().mean());
  CHECK(sd == Approx(100).epsilon(0.15));
}

namespace {

// Members w_s = 40 (cos a_s, sin a_s) over a half circle; P(A | s) of a difference d.
Eigen::MatrixXd MemberP(const std::vector<Eigen::Vector2d>& d) {
  const int S = 72;
  Eigen::MatrixXd P(d.size(), S);
  for (int s = 0; s < S; ++s) {
    const double a = -M_PI / 2 + M_PI * (s + 0.5) / S;
    const Eigen::Vector2d w = 40 * Eigen::Vector2d(std::cos(a), std::sin(a));
    for (size_t i = 0; i < d.size(); ++i) P(i, s) = 1 / (1 + std::exp(-w.dot(d[i])));
  }
  return P;
}

// A difference that splits the members at angle theta (rad).
Eigen::Vector2d Splitting(double theta, double scale = 0.2) {
  return scale * Eigen::Vector2d(-std::sin(theta), std::cos(theta));
}

}  // namespace

TEST_CASE("Information gain picks the informative pair, and a batch has no near-duplicates") {
  // One informative pair among near-duplicates of an uninformative one (every member agrees on
  // it) and a tiny one (a coin flip for every member).
  std::vector<Eigen::Vector2d> d;
  for (int i = 0; i < 6; ++i) d.push_back(Eigen::Vector2d(0.2 + 1e-4 * i, 1e-4 * i));
  d.push_back(Eigen::Vector2d(1e-3, 0));
  d.push_back(Splitting(0.1));  // index 7
  std::vector<double> gains;
  CHECK(GreedyInformationBatch(MemberP(d), 1, &gains) == std::vector<int>{7});
  CHECK(gains[0] > 0.5);
  CHECK(JointInformation(MemberP(d), {0}) < 0.2 * gains[0]);
  CHECK(JointInformation(MemberP(d), {6}) < 1e-3);
  // Four informative directions, each with a near-copy: a batch of 4 takes one of each.
  const std::vector<double> angles{-1.0, -0.35, 0.35, 1.0};
  std::vector<Eigen::Vector2d> pool;
  for (double a : angles) {
    pool.push_back(Splitting(a));
    pool.push_back(Splitting(a + 1e-3) * 1.001);
  }
  const Eigen::MatrixXd P = MemberP(pool);
  const std::vector<int> batch = GreedyInformationBatch(P, 4, &gains);
  REQUIRE(batch.size() == 4);
  std::vector<int> direction;
  for (int i : batch) direction.push_back(i / 2);
  std::sort(direction.begin(), direction.end());
  CHECK(direction == std::vector<int>{0, 1, 2, 3});
  // A near-copy adds little once its twin is asked; the gains add up to the joint information.
  const double alone = JointInformation(P, {0});
  CHECK(JointInformation(P, {0, 1}) - alone < 0.5 * (JointInformation(P, {0, 4}) - alone));
  CHECK(JointInformation(P, batch) == Approx(gains[0] + gains[1] + gains[2] + gains[3]));
  for (size_t j = 1; j < gains.size(); ++j) CHECK(gains[j] <= gains[j - 1] + 1e-9);
}

TEST_CASE("Ensemble disagreement is zero for identical members and positive otherwise") {
  CHECK(Disagreement(Eigen::VectorXd::Constant(5, 0.3)) == Approx(0).margin(1e-12));
  CHECK(Disagreement(Eigen::VectorXd::Constant(5, 0.5)) == Approx(0).margin(1e-12));
  const Eigen::Vector4d split(0.05, 0.95, 0.1, 0.9);
  CHECK(Disagreement(split) > 0.4);
  CHECK(Disagreement(Eigen::Vector2d(0.45, 0.55)) > 0);
  CHECK(Disagreement(Eigen::Vector2d(0.45, 0.55)) < Disagreement(split));
  // The one-pair information is the disagreement.
  Eigen::MatrixXd P = split.transpose();
  CHECK(JointInformation(P, {0}) == Approx(Disagreement(split)));
}

TEST_CASE("Query strategies are found by name in their registry") {
  const std::vector<std::string> names = QueryStrategyNames();
  CHECK(names == std::vector<std::string>{"random", "information_gain", "disagreement"});
  for (const std::string& n : names) CHECK(FindQueryStrategy(n)->name() == n);
  CHECK_FALSE(FindQueryStrategy("magic"));
  CHECK_FALSE(FindQueryStrategy("random")->needs_pool());
  CHECK(FindQueryStrategy("information_gain")->needs_pool());
  CHECK(FindQueryStrategy("disagreement")->committee());
  CHECK_FALSE(FindQueryStrategy("information_gain")->committee());
}

TEST_CASE("Information-gain training against a linear rater learns its weights and resumes") {
  const auto scenes = LoadTrainingScenes({"carry", "handover"}, {}, PlannerOptions{}, 1);
  const auto robot = std::make_shared<RobotModel>(scenes[0].model->world().robot);
  const std::vector<std::string> f{"radius", "height", "orientation"};
  const Eigen::Vector3d truth = Eigen::Vector3d(0.3, 0.9, -0.3).normalized();
  const auto make_rater = [&] {
    return LinearRater(std::make_shared<FeaturizedCost>(robot, f, truth, 10), robot->base_position,
                       150, 0.0, 5);
  };
  LinearRater rater = make_rater();
  const fs::path dir = fs::temp_directory_path() / "stylecost_active_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  TrainOptions o;
  o.config.style = "bench";
  o.config.features = f;
  o.config.labels = 24;
  o.config.strategy = "information_gain";
  o.config.queries.candidates = 12;
  o.label_log = (dir / "labels.jsonl").string();
  const TrainResult r = TrainStyleCost(o, scenes, &rater);
  REQUIRE(r.batches.size() == 6);
  CHECK(r.batches[0].candidates >= 6);
  CHECK(r.batches[1].information > 0);
  CHECK(Cosine(AsFeaturized(r.cost)->featurized().weights(), truth) > 0.9);
  CHECK(r.cost.training["queries"] == "information_gain");
  CHECK(r.cost.training["posterior"]["direction_sd"].size() == 3);
  // A replay of the log asks nothing and gives the same cost.
  TrainOptions again = o;
  again.replay = ReadLabelLog(o.label_log);
  again.label_log = (dir / "again.jsonl").string();
  LinearRater second = make_rater();
  const TrainResult r2 = TrainStyleCost(again, scenes, &second);
  CHECK(second.answered() == 0);
  CHECK(AsFeaturized(r2.cost)->featurized().weights() ==
        AsFeaturized(r.cost)->featurized().weights());
  // A changed strategy is refused, naming it.
  again.config.strategy = "random";
  try {
    TrainStyleCost(again, scenes, &second);
    FAIL("a changed strategy replayed");
  } catch (const InputError& e) {
    CHECK_THAT(e.what(), Catch::Contains("information_gain") && Catch::Contains("random"));
  }
  fs::remove_all(dir);
}
