#include "learn/query_selection.h"

#include <cmath>
#include <stdexcept>

namespace stylecost {
namespace {

double H2(double p) {  // binary entropy, nats
  double h = 0;
  if (p > 0) h -= p * std::log(p);
  if (p < 1) h -= (1 - p) * std::log(1 - p);
  return h;
}

// Entropy of the answer distribution mean_s Q(s, :) (columns: joint outcomes).
double MarginalEntropy(const Eigen::MatrixXd& Q) {
  const Eigen::VectorXd m = Q.colwise().mean();
  double h = 0;
  for (int i = 0; i < m.size(); ++i)
    if (m[i] > 0) h -= m[i] * std::log(m[i]);
  return h;
}

// Q (members x 2^j outcomes) extended by one more answer with P(A) = p (members).
Eigen::MatrixXd Extend(const Eigen::MatrixXd& Q, const Eigen::Ref<const Eigen::VectorXd>& p) {
  Eigen::MatrixXd out(Q.rows(), 2 * Q.cols());
  out.leftCols(Q.cols()) = Q.array().colwise() * p.array();
  out.rightCols(Q.cols()) = Q.array().colwise() * (1 - p.array());
  return out;
}

double MeanEntropy(const Eigen::Ref<const Eigen::VectorXd>& p) {
  double h = 0;
  for (int s = 0; s < p.size(); ++s) h += H2(p[s]);
  return p.size() ? h / p.size() : 0;
}

}  // namespace

double Disagreement(const Eigen::Ref<const Eigen::VectorXd>& p) {
  if (p.size() == 0) return 0;
  return std::max(0.0, H2(p.mean()) - MeanEntropy(p));
}

double JointInformation(const Eigen::MatrixXd& P, const std::vector<int>& chosen) {
  if (chosen.size() > 20) throw std::invalid_argument("JointInformation: at most 20 pairs");
  Eigen::MatrixXd Q = Eigen::MatrixXd::Ones(P.cols(), 1);
  double conditional = 0;
  for (int i : chosen) {
    Q = Extend(Q, P.row(i).transpose());
    conditional += MeanEntropy(P.row(i).transpose());
  }
  return std::max(0.0, MarginalEntropy(Q) - conditional);
}

std::vector<int> GreedyInformationBatch(const Eigen::MatrixXd& P, int k,
                                        std::vector<double>* gains) {
  if (k > 20) throw std::invalid_argument("GreedyInformationBatch: at most 20 picks");
  std::vector<int> chosen;
  std::vector<bool> used(P.rows(), false);
  Eigen::MatrixXd Q = Eigen::MatrixXd::Ones(P.cols(), 1);
  double info = 0, conditional = 0;
  if (gains) gains->clear();
  // Per-candidate mean entropies, computed once.
  Eigen::VectorXd h(P.rows());
  for (int i = 0; i < P.rows(); ++i) h[i] = MeanEntropy(P.row(i).transpose());
  for (int j = 0; j < k && j < P.rows(); ++j) {
    int best = -1;
    double best_info = -1;
    for (int i = 0; i < P.rows(); ++i) {
      if (used[i]) continue;
      const double v = MarginalEntropy(Extend(Q, P.row(i).transpose())) - conditional - h[i];
      if (v > best_info + 1e-12) {
        best_info = v;
        best = i;
      }
    }
    if (best < 0) break;
    used[best] = true;
    chosen.push_back(best);
    Q = Extend(Q, P.row(best).transpose());
    conditional += h[best];
    if (gains) gains->push_back(std::max(0.0, best_info) - info);
    info = std::max(0.0, best_info);
  }
  return chosen;
}

}  // namespace stylecost
