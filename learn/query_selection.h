// Active query selection: which candidate pairs to ask, given a set of members (posterior samples
// of the featurized weights, or the networks of an ensemble) that each predict P(A preferred).
//
// P is candidates x members: P(i, s) = P(A preferred in pair i | member s). The information a
// set Q of answers gives about which member is right (members equally likely) is
//   I(y_Q; s) = H(y_Q) - mean_s H(y_Q | s),
// with the answers independent given the member. A batch is chosen greedily by this joint
// information (each pick the one that adds the most given the picks before), so that a batch of
// 4 is not 4 near-copies: a near-duplicate of a chosen pair adds almost nothing. For one pair it
// is the mutual information between its answer and the weights (Sadigh et al. 2017, Biyik and
// Sadigh 2018) or, for an ensemble, its disagreement (BALD).
#pragma once

#include <Eigen/Core>
#include <vector>

namespace stylecost {

// I(y_Q; s) in nats for the candidates `chosen` (rows of P). At most 20 pairs.
double JointInformation(const Eigen::MatrixXd& P, const std::vector<int>& chosen);

// Disagreement of members about one pair: H(mean p) - mean H(p), nats; 0 when all agree.
double Disagreement(const Eigen::Ref<const Eigen::VectorXd>& p);

// Up to k rows of P chosen greedily by joint information (ties: the lower index); gains[j] is
// what pick j added (nats). At most 20 picks.
std::vector<int> GreedyInformationBatch(const Eigen::MatrixXd& P, int k,
                                        std::vector<double>* gains = nullptr);

}  // namespace stylecost
