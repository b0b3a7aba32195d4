#include "learn/preferences.h"

#include <Eigen/Cholesky>
#include <chrono>
#include <cmath>
#include <numeric>
#include <sstream>

#include "core/error.h"

namespace stylecost {

const char* ToString(Choice c) {
  switch (c) {
    case Choice::kA:
      return "A";
    case Choice::kB:
      return "B";
    default:
      return "tie";
  }
}

std::optional<Choice> ChoiceFromString(const std::string& s) {
  for (Choice c : {Choice::kA, Choice::kB, Choice::kTie})
    if (s == ToString(c)) return c;
  return std::nullopt;
}

double LabelOf(Choice c) { return c == Choice::kA ? 1.0 : c == Choice::kB ? 0.0 : 0.5; }

std::string FitReport::Describe() const {
  std::ostringstream os;
  os.precision(3);
  os << iterations << " iterations, loss " << loss << ", training accuracy " << 100 * accuracy
     << "%, " << 1e3 * seconds << " ms";
  return os.str();
}

namespace {

double Sigmoid(double u) {
  return u >= 0 ? 1 / (1 + std::exp(-u)) : std::exp(u) / (1 + std::exp(u));
}

// Cross-entropy of label y against P = sigma(u), stable for large |u|.
double CrossEntropy(double u, double y) {
  // -y log s(u) - (1 - y) log(1 - s(u)) = softplus(u) - y u
  const double softplus = u > 0 ? u + std::log1p(std::exp(-u)) : std::log1p(std::exp(u));
  return softplus - y * u;
}

}  // namespace

Eigen::VectorXd FitLinear(const std::vector<Eigen::VectorXd>& phi_a,
                          const std::vector<Eigen::VectorXd>& phi_b,
                          const std::vector<Choice>& choices, double l2, FitReport* report) {
  const auto t0 = std::chrono::steady_clock::now();
  const size_t n = choices.size();
  if (n == 0 || phi_a.size() != n || phi_b.size() != n)
    throw std::invalid_argument("FitLinear: one feature vector per side of each pair");
  const int k = static_cast<int>(phi_a[0].size());
  // u = w . (phi_b - phi_a): P(A) = sigma(C_B - C_A).
  Eigen::MatrixXd Dm(k, n);
  Eigen::VectorXd y(n);
  for (size_t i = 0; i < n; ++i) {
    Dm.col(i) = phi_b[i] - phi_a[i];
    y[i] = LabelOf(choices[i]);
  }
  auto loss = [&](const Eigen::VectorXd& w) {
    const Eigen::VectorXd u = Dm.transpose() * w;
    double L = 0;
    for (size_t i = 0; i < n; ++i) L += CrossEntropy(u[i], y[i]);
    return L / n + 0.5 * l2 * w.squaredNorm();
  };
  Eigen::VectorXd w = Eigen::VectorXd::Zero(k);
  double L = loss(w);
  int it = 0;
  for (; it < 100; ++it) {
    const Eigen::VectorXd u = Dm.transpose() * w;
    Eigen::VectorXd g = l2 * w;
    Eigen::MatrixXd H = l2 * Eigen::MatrixXd::Identity(k, k);
    Eigen::VectorXd r(n), s(n);
    for (size_t i = 0; i < n; ++i) {
      const double p = Sigmoid(u[i]);
      r[i] = (p - y[i]) / n;
      s[i] = p * (1 - p) / n;
    }
    g += Dm * r;
    H += Dm * s.asDiagonal() * Dm.transpose();
    const Eigen::VectorXd step = H.ldlt().solve(-g);
    // Backtracking line search (the loss is convex; full steps almost always pass).
    double a = 1;
    double Ln = loss(w + step);
    while (Ln > L + 1e-4 * a * g.dot(step) && a > 1e-8) {
      a *= 0.5;
      Ln = loss(w + a * step);
    }
    w += a * step;
    const double dec = L - Ln;
    L = Ln;
    if (g.norm() < 1e-10 || (a * step).norm() < 1e-12 || std::abs(dec) < 1e-15) {
      ++it;
      break;
    }
  }
  if (report) {
    report->iterations = it;
    report->loss = L;
    int right = 0, counted = 0;
    const Eigen::VectorXd u = Dm.transpose() * w;
    for (size_t i = 0; i < n; ++i) {
      if (choices[i] == Choice::kTie) continue;
      ++counted;
      right += (u[i] > 0) == (choices[i] == Choice::kA);
    }
    report->accuracy = counted ? right / static_cast<double>(counted) : 0;
    report->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  return w;
}

namespace {

// A training pair as network inputs (nin x T each) and its label (P(A preferred)).
struct NeuralItem {
  Eigen::MatrixXd a, b;
  double y;
  int head = 0;  // whose output rows score it (PretrainNeural: one head per style)
};

// Each pair and its rotated copies about the base (Sec. II-E).
std::vector<NeuralItem> AugmentedItems(const std::vector<LabeledPair>& pairs,
                                       const NeuralTrainOptions& o, std::mt19937_64* rng,
                                       int head = 0) {
  std::vector<NeuralItem> items;
  std::uniform_real_distribution<double> angle(-o.max_rotation, o.max_rotation);
  for (const LabeledPair& p : pairs) {
    items.push_back({NeuralInputs(p.a, o.context, o.motion()),
                     NeuralInputs(p.b, o.context, o.motion()), LabelOf(p.choice), 0});
    for (int r = 0; r < o.rotations; ++r) {
      const double th = angle(*rng);
      items.push_back({NeuralInputs(RotateAboutBase(p.a, th), o.context, o.motion()),
                       NeuralInputs(RotateAboutBase(p.b, th), o.context, o.motion()),
                       LabelOf(p.choice), 0});
    }
  }
  for (NeuralItem& it : items) it.head = head;
  return items;
}

// Input normalization: mean and standard deviation of every input over the training set; the
// items are normalized in place.
void ApplyNormalization(std::vector<NeuralItem>* items, const Eigen::VectorXd& mean,
                        const Eigen::VectorXd& scale) {
  for (NeuralItem& it : *items)
    for (Eigen::MatrixXd* m : {&it.a, &it.b}) {
      m->colwise() -= mean;
      m->array().colwise() /= scale.array();
    }
}

void Normalize(std::vector<NeuralItem>* items, Eigen::VectorXd* mean, Eigen::VectorXd* scale) {
  const int nin = static_cast<int>(items->front().a.rows());
  *mean = Eigen::VectorXd::Zero(nin);
  Eigen::VectorXd sq = Eigen::VectorXd::Zero(nin);
  double cols = 0;
  for (const NeuralItem& it : *items)
    for (const Eigen::MatrixXd* m : {&it.a, &it.b}) {
      *mean += m->rowwise().sum();
      sq += m->array().square().matrix().rowwise().sum();
      cols += m->cols();
    }
  *mean /= cols;
  *scale = (sq / cols - mean->cwiseProduct(*mean)).cwiseMax(0).cwiseSqrt();
  *scale = scale->cwiseMax(1e-2);  // constant inputs (a joint never moved) keep scale 0.01
  ApplyNormalization(items, *mean, *scale);
}

// One minibatch's Bradley-Terry cross-entropy of C = sum_t ||y_t||^2 and its gradient in Y. An
// item's cost reads its head's K output rows (K = Y.rows() with one head).
double BatchLoss(const Eigen::MatrixXd& Y, const std::vector<NeuralItem>& items,
                 const std::vector<int>& batch, int T, int K, Eigen::MatrixXd* dY) {
  const int B = static_cast<int>(batch.size());
  dY->setZero(Y.rows(), Y.cols());
  double L = 0;
  for (int i = 0; i < B; ++i) {
    const int r = items[batch[i]].head * K;
    const auto ya = Y.block(r, 2 * i * T, K, T), yb = Y.block(r, (2 * i + 1) * T, K, T);
    const double u = yb.squaredNorm() - ya.squaredNorm(), y = items[batch[i]].y;
    L += CrossEntropy(u, y) / B;
    const double dLdu = (Sigmoid(u) - y) / B;
    dY->block(r, 2 * i * T, K, T) = -dLdu * 2 * ya;
    dY->block(r, (2 * i + 1) * T, K, T) = dLdu * 2 * yb;
  }
  return L;
}

// Adam with dropout on shuffled minibatches; returns the last step's loss. K: output rows per
// head. `trainable` (1 or 0 per parameter, or empty for all): frozen parameters keep their values
// (no gradient, no weight decay).
double TrainAdam(const std::vector<NeuralItem>& items, const NeuralTrainOptions& o, int T, int K,
                 std::mt19937_64* rng, Mlp* net, const Eigen::VectorXd& trainable = {}) {
  Eigen::VectorXd theta = net->params();
  Eigen::VectorXd m1 = Eigen::VectorXd::Zero(theta.size()), m2 = m1, grad(theta.size());
  const double b1 = 0.9, b2 = 0.999, eps = 1e-8;
  const int B = std::min<int>(o.batch, static_cast<int>(items.size()));
  std::vector<int> order(items.size());
  std::iota(order.begin(), order.end(), 0);
  size_t cursor = order.size();
  Eigen::MatrixXd Z(items[0].a.rows(), 2 * B * T), dY;
  double last_loss = 0;
  for (int step = 0; step < o.steps; ++step) {
    std::vector<int> batch;  // the next minibatch (reshuffled each pass)
    for (int i = 0; i < B; ++i) {
      if (cursor >= order.size()) {
        std::shuffle(order.begin(), order.end(), *rng);
        cursor = 0;
      }
      batch.push_back(order[cursor++]);
    }
    for (int i = 0; i < B; ++i) {
      Z.middleCols(2 * i * T, T) = items[batch[i]].a;
      Z.middleCols((2 * i + 1) * T, T) = items[batch[i]].b;
    }
    Mlp::Cache cache;
    const Eigen::MatrixXd Y = net->Forward(Z, &cache, o.dropout, rng);
    const double L = BatchLoss(Y, items, batch, T, K, &dY);
    grad.setZero();
    net->Backward(cache, dY, &grad);
    grad += o.l2 * theta;
    if (trainable.size()) {
      grad.array() *= trainable.array();
      last_loss = L + 0.5 * o.l2 * theta.cwiseProduct(trainable).squaredNorm();
    } else {
      last_loss = L + 0.5 * o.l2 * theta.squaredNorm();
    }
    m1 = b1 * m1 + (1 - b1) * grad;
    m2 = b2 * m2 + (1 - b2) * grad.cwiseProduct(grad);
    const double c1 = 1 - std::pow(b1, step + 1), c2 = 1 - std::pow(b2, step + 1);
    theta.array() -= o.learning_rate * (m1.array() / c1) / ((m2.array() / c2).sqrt() + eps);
    net->set_params(theta);
  }
  return last_loss;
}

// 1 / the spread of C over the training motions, so that the cost's differences between motions
// are O(1) (as for the unit-norm featurized weights) and lambda keeps its meaning. Preferences
// (the ordering) are unchanged by it.
double OutputScale(const NeuralCost& raw, const std::vector<LabeledPair>& pairs) {
  std::vector<double> c;
  for (const LabeledPair& p : pairs) {
    c.push_back(raw.Value(p.a));
    c.push_back(raw.Value(p.b));
  }
  double m = 0, m2 = 0;
  for (double v : c) {
    m += v / c.size();
    m2 += v * v / c.size();
  }
  const double spread = std::sqrt(std::max(0.0, m2 - m * m));
  return spread > 1e-12 ? 1 / spread : 1.0;
}

}  // namespace

Eigen::MatrixXd DifferenceInputMap(int D, int context, bool motion) {
  const int n = NeuralInputSize(D, context, motion);
  Eigen::MatrixXd M = Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(D, D);
  M.block(D, 0, D, D) = I;  // x[t] - x[t-1]
  M.block(D, D, D, D) = -I;
  if (context == 3) {  // x[t] - 2 x[t-1] + x[t-2]
    M.block(2 * D, 0, D, D) = I;
    M.block(2 * D, D, D, D) = -2 * I;
    M.block(2 * D, 2 * D, D, D) = I;
  }
  return M;
}

Mlp FoldInputMap(const Mlp& net, const Eigen::MatrixXd& M, const Eigen::VectorXd& mean,
                 const Eigen::VectorXd& scale) {
  Mlp out = net;
  const Eigen::MatrixXd W = net.W()[0] * scale.cwiseInverse().asDiagonal();
  out.W()[0] = W * M;
  out.b()[0] = net.b()[0] - W * mean;
  return out;
}

namespace {

void CheckNeuralOptions(const NeuralTrainOptions& o) {
  if (o.dropout < 0 || o.dropout >= 1 || o.steps < 0 || o.batch < 1 || o.rotations < 0)
    throw InputError("neural training: dropout in [0, 1), steps >= 0, batch >= 1, rotations >= 0");
  if (o.context != 2 && o.context != 3)
    throw InputError("neural training: context must be 2 (the paper's) or 3");
  if (o.inputs != "paper" && o.inputs != "motion")
    throw InputError("neural training: inputs must be paper or motion, got '" + o.inputs + "'");
}

// Waypoints per motion, the same for every item (else InputError).
int WaypointCount(const std::vector<NeuralItem>& items) {
  const int T = static_cast<int>(items[0].a.cols());
  for (const NeuralItem& it : items)
    if (it.a.cols() != T || it.b.cols() != T)
      throw InputError("neural training: every motion must have the same number of waypoints");
  return T;
}

// A fresh network: Glorot layers, the output layer scaled by output_init, biases output_bias.
Mlp FreshNetwork(std::vector<int> sizes, const NeuralTrainOptions& o) {
  Mlp net(std::move(sizes), o.seed);
  net.W().back() *= o.output_init;
  net.b().back().setConstant(o.output_bias);
  return net;
}

NeuralCost FinishedCost(std::shared_ptr<const RobotModel> robot, const Mlp& net,
                        const Eigen::VectorXd& mean, const Eigen::VectorXd& scale, bool motion,
                        const std::vector<LabeledPair>& pairs, double last_loss, int steps,
                        std::chrono::steady_clock::time_point t0, FitReport* report) {
  NeuralCost cost(robot, net, mean, scale,
                  OutputScale(NeuralCost(robot, net, mean, scale, 1.0, motion), pairs), motion);
  if (report) {
    report->iterations = steps;
    report->loss = last_loss;
    report->accuracy =
        PreferenceAccuracy([&](const WaypointStates& s) { return cost.Value(s); }, pairs);
    report->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  return cost;
}

}  // namespace

NeuralCost FitNeural(std::shared_ptr<const RobotModel> robot, const std::vector<LabeledPair>& pairs,
                     const NeuralTrainOptions& o, FitReport* report) {
  const auto t0 = std::chrono::steady_clock::now();
  if (pairs.empty()) throw std::invalid_argument("FitNeural: no pairs");
  CheckNeuralOptions(o);
  std::mt19937_64 rng(o.seed);
  const int nin = NeuralInputSize(robot->dof(), o.context, o.motion());
  std::vector<NeuralItem> items = AugmentedItems(pairs, o, &rng);
  const Eigen::MatrixXd M = DifferenceInputMap(robot->dof(), o.context, o.motion());
  if (o.differences)
    for (NeuralItem& it : items) {
      it.a = M * it.a;
      it.b = M * it.b;
    }
  Eigen::VectorXd mean, scale;
  Normalize(&items, &mean, &scale);
  std::vector<int> sizes{nin};
  for (int h : o.hidden) sizes.push_back(h);
  sizes.push_back(o.outputs);
  Mlp net = FreshNetwork(sizes, o);
  const int T = WaypointCount(items);
  const double last_loss = TrainAdam(items, o, T, o.outputs, &rng, &net);
  if (o.differences) {
    net = FoldInputMap(net, M, mean, scale);
    mean = Eigen::VectorXd::Zero(nin);
    scale = Eigen::VectorXd::Ones(nin);
  }
  return FinishedCost(robot, net, mean, scale, o.motion(), pairs, last_loss, o.steps, t0, report);
}

Mlp NeuralHead(const NeuralBody& body, int k) {
  std::vector<int> sizes = body.net.sizes();
  const int K = sizes.back() = body.outputs, L = body.net.num_layers();
  Mlp m(sizes, 0);
  for (int l = 0; l + 1 < L; ++l) {
    m.W()[l] = body.net.W()[l];
    m.b()[l] = body.net.b()[l];
  }
  m.W().back() = body.net.W().back().middleRows(k * K, K);
  m.b().back() = body.net.b().back().segment(k * K, K);
  return m;
}

NeuralBody PretrainNeural(std::shared_ptr<const RobotModel> robot,
                          const std::vector<std::pair<std::string, std::vector<LabeledPair>>>& data,
                          const NeuralTrainOptions& o, FitReport* report) {
  const auto t0 = std::chrono::steady_clock::now();
  if (data.empty()) throw InputError("pretraining: no styles given");
  CheckNeuralOptions(o);
  std::mt19937_64 rng(o.seed);
  const int nin = NeuralInputSize(robot->dof(), o.context, o.motion());
  std::vector<NeuralItem> items;
  for (size_t k = 0; k < data.size(); ++k) {
    if (data[k].second.empty())
      throw InputError("pretraining: style '" + data[k].first + "' has no labelled pairs");
    for (size_t j = 0; j < k; ++j)
      if (data[j].first == data[k].first)
        throw InputError("pretraining: style '" + data[k].first + "' given twice");
    for (NeuralItem& it : AugmentedItems(data[k].second, o, &rng, static_cast<int>(k)))
      items.push_back(std::move(it));
  }
  const Eigen::MatrixXd M = DifferenceInputMap(robot->dof(), o.context, o.motion());
  if (o.differences)
    for (NeuralItem& it : items) {
      it.a = M * it.a;
      it.b = M * it.b;
    }
  NeuralBody body;
  Normalize(&items, &body.input_mean, &body.input_scale);
  std::vector<int> sizes{nin};
  for (int h : o.hidden) sizes.push_back(h);
  sizes.push_back(o.outputs * static_cast<int>(data.size()));
  body.net = FreshNetwork(sizes, o);
  const int T = WaypointCount(items);
  const double last_loss = TrainAdam(items, o, T, o.outputs, &rng, &body.net);
  if (o.differences) {
    body.net = FoldInputMap(body.net, M, body.input_mean, body.input_scale);
    body.input_mean = Eigen::VectorXd::Zero(nin);
    body.input_scale = Eigen::VectorXd::Ones(nin);
  }
  body.outputs = o.outputs;
  body.inputs = o.inputs;
  body.context = o.context;
  int right = 0, counted = 0;
  for (size_t k = 0; k < data.size(); ++k) {
    body.styles.push_back(data[k].first);
    body.pairs.push_back(static_cast<int>(data[k].second.size()));
    const NeuralCost head(robot, NeuralHead(body, static_cast<int>(k)), body.input_mean,
                          body.input_scale, 1.0, o.motion());
    for (const LabeledPair& p : data[k].second) {
      if (p.choice == Choice::kTie) continue;
      ++counted;
      right += (head.Value(p.a) < head.Value(p.b)) == (p.choice == Choice::kA);
    }
  }
  body.training_accuracy = counted ? right / static_cast<double>(counted) : 0;
  if (report) {
    report->iterations = o.steps;
    report->loss = last_loss;
    report->accuracy = body.training_accuracy;
    report->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  return body;
}

std::string BodyMismatch(const NeuralBody& body, const NeuralTrainOptions& o) {
  if (o.inputs != body.inputs)
    return "the body reads the '" + body.inputs + "' inputs; neural.inputs is '" + o.inputs + "'";
  if (o.context != body.context)
    return "the body reads " + std::to_string(body.context) +
           " waypoints per input; neural.context is " + std::to_string(o.context);
  if (o.differences)
    return "the body reads the inputs as they are; neural.differences must be false";
  return "";
}

NeuralCost FitNeuralFrom(const NeuralBody& body, std::shared_ptr<const RobotModel> robot,
                         const std::vector<LabeledPair>& pairs, const NeuralTrainOptions& o,
                         FitReport* report) {
  const auto t0 = std::chrono::steady_clock::now();
  if (pairs.empty()) throw std::invalid_argument("FitNeuralFrom: no pairs");
  CheckNeuralOptions(o);
  if (const std::string e = BodyMismatch(body, o); !e.empty())
    throw InputError("neural.pretrained: " + e);
  if (o.fine_tune != "head" && o.fine_tune != "all")
    throw InputError("neural.fine_tune: expected head or all, got '" + o.fine_tune + "'");
  const int nin = NeuralInputSize(robot->dof(), o.context, o.motion());
  if (body.net.inputs() != nin || body.input_mean.size() != nin || body.input_scale.size() != nin)
    throw InputError("neural.pretrained: the body reads " + std::to_string(body.net.inputs()) +
                     " inputs; a " + std::to_string(robot->dof()) + "-joint arm's '" + o.inputs +
                     "' inputs are " + std::to_string(nin) + " (a body from another robot?)");
  std::mt19937_64 rng(o.seed);
  std::vector<NeuralItem> items = AugmentedItems(pairs, o, &rng);
  ApplyNormalization(&items, body.input_mean, body.input_scale);
  std::vector<int> sizes = body.net.sizes();
  sizes.back() = o.outputs;
  Mlp net = FreshNetwork(sizes, o);
  const int L = net.num_layers();
  for (int l = 0; l + 1 < L; ++l) {
    net.W()[l] = body.net.W()[l];
    net.b()[l] = body.net.b()[l];
  }
  Eigen::VectorXd trainable;
  if (o.fine_tune == "head") {  // the output layer's parameters are the last ones (Mlp::params)
    trainable = Eigen::VectorXd::Zero(net.num_params());
    trainable.tail(net.W().back().size() + net.b().back().size()).setOnes();
  }
  const int T = WaypointCount(items);
  const double last_loss = TrainAdam(items, o, T, o.outputs, &rng, &net, trainable);
  return FinishedCost(robot, net, body.input_mean, body.input_scale, o.motion(), pairs, last_loss,
                      o.steps, t0, report);
}

double PreferenceAccuracy(const std::function<double(const WaypointStates&)>& score,
                          const std::vector<LabeledPair>& pairs) {
  int right = 0, counted = 0;
  for (const LabeledPair& p : pairs) {
    if (p.choice == Choice::kTie) continue;
    ++counted;
    right += (score(p.a) < score(p.b)) == (p.choice == Choice::kA);
  }
  return counted ? right / static_cast<double>(counted) : 0;
}

}  // namespace stylecost
