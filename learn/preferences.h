// Learning costs from pairwise preferences (paper, Section II-D, Eq. 8).
//
// Bradley-Terry: P(A preferred) = exp(-C(A)) / (exp(-C(A)) + exp(-C(B))) = sigma(C(B) - C(A)).
// Loss: mean cross-entropy over the labelled pairs plus L2 regularization. A "can't decide"
// answer (tie) is kept as a soft label of 0.5: it pulls the two costs together.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "core/config_rule.h"
#include "core/neural_cost.h"
#include "core/style_features.h"

namespace stylecost {

enum class Choice { kA, kB, kTie };
const char* ToString(Choice c);
// "A", "B", "tie" (ToString's inverse); nullopt for anything else.
std::optional<Choice> ChoiceFromString(const std::string& s);
double LabelOf(Choice c);  // P(A preferred): 1, 0, 0.5

struct LabeledPair {
  WaypointStates a, b;
  Choice choice = Choice::kTie;
};

struct FitReport {
  int iterations = 0;   // Newton iterations or Adam steps
  double loss = 0;      // final training loss (mean cross-entropy + regularization)
  double accuracy = 0;  // training pairs (not ties) ordered as labelled
  double seconds = 0;
  std::string Describe() const;
};

// Featurized cost: fits w of C = w^T phi by Newton's method (the loss is convex; a few
// iterations). phi_a, phi_b: features of each pair's motions.
Eigen::VectorXd FitLinear(const std::vector<Eigen::VectorXd>& phi_a,
                          const std::vector<Eigen::VectorXd>& phi_b,
                          const std::vector<Choice>& choices, double l2, FitReport* report);

struct NeuralTrainOptions {
  std::vector<int> hidden{42, 21};
  int outputs = 21;
  double dropout = 0.1;  // after each hidden layer, training only
  int steps = 400;       // Adam steps
  int batch = 32;        // pairs per step (all when fewer)
  double learning_rate = 3e-3;
  double l2 = 1e-2;            // weight decay on the parameters (the paper's setup: 1e-4)
  int rotations = 2;           // augmented copies of each pair, rotated about the base (Sec. II-E)
  double max_rotation = M_PI;  // copies rotate by a uniform angle in [-max, max] (rad)
  // The output layer's initial weights are Glorot's times this (1: the paper's network), its
  // biases output_bias: small weights start the cost nearly flat, so that few labels do not
  // leave the random structure of a fresh network in it.
  // Defaults from `stylecost bench-queries` (learn/README.md); the paper's network is
  // output_init 1, output_bias 0, l2 1e-4.
  double output_init = 0.05;
  double output_bias = 0.2;
  // Waypoints each step's network reads: 2 (the paper's: x[t], x[t-1]) or 3 (adds x[t-2], so
  // that a cost can read changes of speed: core/neural_cost.h).
  int context = 2;
  // Train on differences: the network's first layer reads [x[t], x[t] - x[t-1], (x[t] - 2
  // x[t-1] + x[t-2]), ...] (each normalized over the training motions) in the place of the
  // waypoints; the map is linear, so afterwards it is folded into the first layer
  // (FoldInputMap) and the cost is the same kind of network on the waypoints, with the same
  // file format. It changes what is easy to learn (and what weight decay shrinks): steps and
  // changes of speed get inputs of their own scale.
  bool differences = false;
  // What each step's network reads: "paper" (x[t], x[t-1], t / (T - 1), the hand's position and
  // pointing direction) or "motion" (those and the step's motion context: its hand and joint
  // step over the motion's peak and mean, the fraction of the path done; core/motion_context.h),
  // so that a sum over steps can judge pauses and surges relative to the motion's own pace.
  std::string inputs = "paper";
  bool motion() const { return inputs == "motion"; }
  // A pretrained body (`stylecost pretrain`: hidden layers learned from other styles' labels,
  // learn/pretrain.h): the network starts from its hidden layers and input normalization, with a
  // fresh output layer; "" for a fresh network. Its inputs, context and hidden sizes are the
  // file's (inputs and context here must match it).
  std::string pretrained;
  // With a pretrained body: "head" trains the output layer only (the body stays as learned),
  // "all" trains every layer from the body.
  std::string fine_tune = "head";
  uint64_t seed = 1;  // not a file field: the runner derives it per job
  template <class V>
  void Visit(V& v) {
    v("hidden", hidden, Rule::AtLeast(1));
    v("outputs", outputs, Rule::AtLeast(1));
    v("dropout", dropout, Rule::UnitOpen());
    v("steps", steps, Rule::AtLeast(1));
    v("batch", batch, Rule::AtLeast(1));
    v("learning_rate", learning_rate, Rule::Positive());
    v("l2", l2, Rule::NonNegative());
    v("rotations", rotations, Rule::AtLeast(0));
    v("max_rotation", max_rotation, Rule::NonNegative());
    v("output_init", output_init, Rule::NonNegative());
    v("output_bias", output_bias);
    v("context", context, Rule::Range(2, 3));
    v("differences", differences);
    v.OneOf("inputs", inputs, {"paper", "motion"});
    v("pretrained", pretrained);
    v.OneOf("fine_tune", fine_tune, {"head", "all"});
  }
};

// The linear map from the raw inputs (NeuralInputs) to the difference inputs (n x n; the motion
// inputs, when there, pass through).
Eigen::MatrixXd DifferenceInputMap(int D, int context, bool motion = false);
// Folds z = (M in - mean) / scale into the first layer, so that the returned network on raw
// inputs `in` (normalization mean 0, scale 1) computes what `net` computed on z.
Mlp FoldInputMap(const Mlp& net, const Eigen::MatrixXd& M, const Eigen::VectorXd& mean,
                 const Eigen::VectorXd& scale);

// Neural cost: trains a fresh network (seeded) on the pairs with Adam, with dropout and the
// rotation augmentation; input normalization from the (augmented) training inputs.
NeuralCost FitNeural(std::shared_ptr<const RobotModel> robot, const std::vector<LabeledPair>& pairs,
                     const NeuralTrainOptions& o, FitReport* report);

// A network with one output layer (head) per style over shared hidden layers, learned from the
// labels of several styles at once (learn/pretrain.h writes and reads it).
struct NeuralBody {
  Mlp net;                          // sizes: inputs, hidden..., outputs * styles.size()
  int outputs = 0;                  // per head
  std::vector<std::string> styles;  // head k's style
  std::vector<int> pairs;           // labelled pairs per style
  Eigen::VectorXd input_mean, input_scale;
  std::string inputs = "paper";  // NeuralTrainOptions::inputs
  int context = 2;
  double training_accuracy = 0;  // over every style's pairs, each scored by its own head
};

// Learns a body from each style's pairs (style name, pairs): the hidden layers are shared, each
// style has its own output layer; dropout, rotations, Adam and weight decay as FitNeural.
// o.steps counts Adam steps over all styles.
NeuralBody PretrainNeural(std::shared_ptr<const RobotModel> robot,
                          const std::vector<std::pair<std::string, std::vector<LabeledPair>>>& data,
                          const NeuralTrainOptions& o, FitReport* report);

// Style k's network of a body: the shared hidden layers and head k (outputs rows).
Mlp NeuralHead(const NeuralBody& body, int k);

// "" when a network with options o can start from the body, else what does not fit ("the body
// reads the 'paper' inputs; neural.inputs is 'motion'").
std::string BodyMismatch(const NeuralBody& body, const NeuralTrainOptions& o);

// FitNeural from a body (o.pretrained is not read: the caller loaded `body`): the hidden layers
// and input normalization are the body's, the output layer fresh; o.fine_tune says which layers
// train. Throws InputError when the body does not fit the robot or o's inputs and context.
NeuralCost FitNeuralFrom(const NeuralBody& body, std::shared_ptr<const RobotModel> robot,
                         const std::vector<LabeledPair>& pairs, const NeuralTrainOptions& o,
                         FitReport* report);

// Fraction of the pairs (ties left out) that `score` orders as labelled (lower score preferred).
double PreferenceAccuracy(const std::function<double(const WaypointStates&)>& score,
                          const std::vector<LabeledPair>& pairs);

}  // namespace stylecost
