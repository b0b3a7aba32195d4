// The neural style cost C^NN(x) = sum_t ||y_t||^2 (paper, Section II-C).
//
// y_t = MLP(z_t), z_t = (in_t - mean) / scale, in_t = [x[t], x[t-1], t / (T - 1), end-effector
// position (m), pointing direction] (x[-1] = x[0]): 2 D + 7 inputs (21 for the 7-DOF arm). The
// MLP has tanh hidden layers (42 and 21 units by default), a linear output (21), and dropout
// after each hidden layer in training only. Written with Eigen; backpropagation is analytic, to
// the parameters (learning) and through forward kinematics to the waypoints (optimization).
// The Hessian given to the optimizer is Gauss-Newton, 2 sum_t J_t^T J_t (a sum of squares).
// Context 3 (an extension; the paper's is 2): in_t also holds x[t-2] (x[-2] = x[0]) after
// x[t-1], 3 D + 7 inputs, so a step's cost can read the change of speed (second differences).
// The context follows from the network's input count. Its Gauss-Newton term then couples
// x[t] and x[t-2], outside the block-tridiagonal band; the band keeps the PSD upper bound
// J^T J + (J_t - J_{t-2})^T (J_t - J_{t-2}) restricted to it: the (t, t-2) cross term
// J_t^T J_{t-2} + J_{t-2}^T J_t is replaced by J_t^T J_t + J_{t-2}^T J_{t-2} on the diagonal.
// Motion inputs (an extension, issue 25; `neural.inputs: motion`): in_t also holds the step's
// motion context (core/motion_context.h: its hand and joint step, each over the motion's smooth
// peak and its mean, the fraction of the path done, the previous step's peak ratio), 8 more
// inputs after the paper's. They depend on the whole motion, so the gradient is dense (exact);
// the Gauss-Newton Hessian holds the normalizers fixed (LocalMotionJacobians), which keeps it
// PSD and block-tridiagonal ("frozen-context Gauss-Newton"). The planner uses the dense
// Hessian instead (HasDenseHessian: AddDifferencedHessian, the PSD part of differences of the
// exact gradient). Measured (bench-learn, 30 random instances per style, one cost each, T =
// 10): success 27% -> 100% for sad, median 101x -> 5.2x SSD's; hesitant 8.3x -> 4.6x, happy
// 5.8x -> 3.9x, both 100% either way.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "core/cost.h"
#include "core/kinematics.h"
#include "core/motion_context.h"
#include "core/style_features.h"

namespace stylecost {

class Mlp {
 public:
  Mlp() = default;
  // sizes: input, hidden..., output. Glorot-uniform weights, zero biases, from the seed.
  Mlp(std::vector<int> sizes, uint64_t seed);
  const std::vector<int>& sizes() const { return sizes_; }
  int inputs() const { return sizes_.front(); }
  int outputs() const { return sizes_.back(); }
  int num_layers() const { return static_cast<int>(W_.size()); }
  int num_params() const;
  // Parameters flattened layer by layer (W column-major, then b).
  Eigen::VectorXd params() const;
  void set_params(const Eigen::VectorXd& p);
  std::vector<Eigen::MatrixXd>& W() { return W_; }
  std::vector<Eigen::VectorXd>& b() { return b_; }
  const std::vector<Eigen::MatrixXd>& W() const { return W_; }
  const std::vector<Eigen::VectorXd>& b() const { return b_; }

  // Forward pass on the columns of Z (inputs x N). `acts` keeps the hidden activations (after
  // dropout) for Backward. With dropout p > 0 and an rng, hidden units are dropped (inverted
  // dropout; the masks go into `masks`).
  struct Cache {
    std::vector<Eigen::MatrixXd> acts;   // a_0 = Z, a_1 ... a_{L-1} hidden (after dropout)
    std::vector<Eigen::MatrixXd> masks;  // per hidden layer (empty without dropout)
  };
  Eigen::MatrixXd Forward(const Eigen::Ref<const Eigen::MatrixXd>& Z, Cache* cache,
                          double dropout = 0, std::mt19937_64* rng = nullptr) const;
  // Given dL/dY (outputs x N), adds dL/dparams to grad (flattened like params()) if not null,
  // and returns dL/dZ.
  Eigen::MatrixXd Backward(const Cache& cache, const Eigen::Ref<const Eigen::MatrixXd>& dY,
                           Eigen::VectorXd* grad) const;
  // dy/dz (outputs x inputs) at one input column z (no dropout).
  Eigen::MatrixXd InputJacobian(const Eigen::Ref<const Eigen::VectorXd>& z) const;

 private:
  std::vector<int> sizes_;
  std::vector<Eigen::MatrixXd> W_;
  std::vector<Eigen::VectorXd> b_;
};

// Builds the raw network inputs in_t (context D + 7 rows, + kMotionContextSize with motion; one
// column per waypoint) from states. context: waypoints per input, 2 (the paper's: x[t], x[t-1])
// or 3 (adds x[t-2]).
Eigen::MatrixXd NeuralInputs(const WaypointStates& s, int context = 2, bool motion = false);
int NeuralInputSize(int D, int context = 2, bool motion = false);

class NeuralCost final : public Cost {
 public:
  // Throws InputError when sizes do not fit (mlp inputs not 2 D + 7 or 3 D + 7, plus
  // kMotionContextSize with motion inputs; mean/scale sizes).
  // C = output_scale * sum_t ||y_t||^2 (output_scale > 0 sets the trade-off with SSD).
  NeuralCost(std::shared_ptr<const RobotModel> robot, Mlp mlp, Eigen::VectorXd input_mean,
             Eigen::VectorXd input_scale, double output_scale = 1.0, bool motion = false);
  double output_scale() const { return out_scale_; }
  int context() const { return context_; }  // waypoints per input, 2 or 3
  bool motion() const { return motion_; }   // the motion-context inputs follow the paper's
  const Mlp& mlp() const { return mlp_; }
  const Eigen::VectorXd& input_mean() const { return mean_; }
  const Eigen::VectorXd& input_scale() const { return scale_; }
  // Normalized inputs z (columns) of some states.
  Eigen::MatrixXd Normalized(const WaypointStates& s) const;
  // C of some states (tracked motions), no gradient.
  double Value(const WaypointStates& s) const;
  bool HessianIsExact() const override { return false; }
  bool HasDenseHessian() const override { return motion_; }
  int ExpectedDof() const override { return robot_->dof(); }
  std::string Describe() const override;

 private:
  double DoEval(const Eigen::Ref<const Eigen::MatrixXd>& x, Eigen::MatrixXd* grad) const override;
  void DoAddDenseHessian(const Eigen::Ref<const Eigen::MatrixXd>& x, double weight,
                         Eigen::MatrixXd* H) const override;
  void DoAddHessian(const Eigen::Ref<const Eigen::MatrixXd>& x, double weight,
                    BlockTridiagonal* H) const override;
  // d in_t / d x[t - k] (inputs x D, unnormalized) for k = 0 .. context - 1, each lag that
  // clamps to the same waypoint (x[-1] = x[0]) summed into the first of them; *waypoints the
  // waypoint of each entry (Dk[k] is zero for a merged lag).
  // mc: the motion context (motion inputs only), its normalizers held fixed.
  void InputDerivatives(const FeatureGeometry& g, const MotionContext& mc, int t,
                        std::vector<Eigen::MatrixXd>* Dk, std::vector<int>* waypoints) const;
  std::shared_ptr<const RobotModel> robot_;
  Mlp mlp_;
  Eigen::VectorXd mean_, scale_;
  double out_scale_ = 1.0;
  int context_ = 2;
  bool motion_ = false;
};

}  // namespace stylecost
