// learn/posterior: the featurized posterior sampler.
#include "learn/posterior.h"

#include <catch2/catch.hpp>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "core/file_util.h"
#include "learn/kinds/featurized.h"
#include "learn/kinds/neural.h"
#include "learn/linear_rater.h"
#include "learn/query_selection.h"
#include "learn/trainer.h"
#include "tests/learn/learn_test_util.h"

using namespace stylecost;
using namespace stylecost::test;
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
