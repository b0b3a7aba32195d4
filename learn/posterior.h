// The featurized learner as a posterior (Bayesian Bradley-Terry): weights w of C = w^T phi with a
// Gaussian prior N(0, sigma^2 I), sigma = prior_norm / sqrt(k) (so that the expected ||w||, the
// preference model's inverse temperature, does not grow with the number of weights k), and the
// likelihood of the labels,
//   P(A preferred | w) = lapse / 2 + (1 - lapse) sigma(w . (phi_B - phi_A)),  ties a soft label
// of 0.5 (the lapse: a labeler sometimes answers at random; the MAP, the sampler's start,
// leaves it out),
// sampled by Metropolis-Hastings with a Gaussian random walk shaped by the Laplace approximation
// at the MAP (its Hessian), the step size adapted during burn-in. Seeded: the same labels and
// seed give the same samples.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "core/config_rule.h"
#include "learn/preferences.h"

namespace stylecost {

struct PosteriorOptions {
  double prior_norm = 150;  // prior rms ||w|| (per unit of the features: m, rad)
  int samples = 200;        // kept samples
  int burn_in = 300;        // steps before the first kept sample (the step size adapts here)
  int thin = 4;             // steps between kept samples
  double lapse = 0;         // probability of a random answer in the likelihood
  template <class V>
  void Visit(V& v) {
    v("prior_norm", prior_norm, Rule::Positive());
    v("samples", samples, Rule::AtLeast(2));
    v("burn_in", burn_in, Rule::AtLeast(0));
    v("thin", thin, Rule::AtLeast(1));
    v("lapse", lapse, Rule::UnitOpen());
  }
};

struct LinearPosterior {
  Eigen::VectorXd map;      // k: the MAP weights
  Eigen::MatrixXd samples;  // k x S
  double acceptance = 0;    // after burn-in; 1 when drawn from the prior (no labels)
  double seconds = 0;
  // The normalized mean of the unit-norm samples: the learned cost's direction.
  Eigen::VectorXd MeanDirection() const;
  // Standard deviation of each component of the unit-norm samples (how sure the learner is).
  Eigen::VectorXd DirectionSpread() const;
  // Mean cosine of the samples to `truth` (APReL's alignment measure).
  double MeanCosine(const Eigen::VectorXd& truth) const;
};

// dphi[i] = phi(B_i) - phi(A_i) of labelled pair i. No labels: the samples are prior draws.
LinearPosterior SampleLinearPosterior(const std::vector<Eigen::VectorXd>& dphi,
                                      const std::vector<Choice>& choices, int k,
                                      const PosteriorOptions& o, uint64_t seed);

// Log posterior density (up to a constant) of w; exposed for tests.
double LogPosterior(const Eigen::VectorXd& w, const Eigen::MatrixXd& D, const Eigen::VectorXd& y,
                    double sigma, double lapse = 0);
// The prior's sd per weight: prior_norm / sqrt(k).
double PriorSigma(const PosteriorOptions& o, int k);

// Cosine of the angle between a and b (0 when either is zero).
double Cosine(const Eigen::VectorXd& a, const Eigen::VectorXd& b);

}  // namespace stylecost
