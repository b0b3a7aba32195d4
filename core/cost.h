// The cost interface shared by SSD, featurized and neural style costs.
//
// A cost maps a trajectory x (D x T waypoints, radians) to a scalar and returns the exact
// gradient with respect to every waypoint in the same call. It also adds a positive
// semi-definite Hessian approximation (exact where the cost is quadratic, Gauss-Newton for sums
// of squares) in block-tridiagonal form: costs may couple only waypoints t and t +/- 1, which all
// of the paper's costs do, and this keeps the optimizer's sparsity pattern fixed.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

namespace stylecost {

// Symmetric block-tridiagonal matrix over T waypoints with D x D blocks.
// diag[t] is block (t, t); lower[t] is block (t + 1, t).
struct BlockTridiagonal {
  BlockTridiagonal() = default;
  BlockTridiagonal(int D, int T);
  void SetZero();
  Eigen::MatrixXd ToDense() const;  // (D T) x (D T), waypoint-major (x[0] first)
  int D = 0, T = 0;
  std::vector<Eigen::MatrixXd> diag, lower;
};

class Cost {
 public:
  virtual ~Cost() = default;
  // Value of the cost at x (D x T). If grad is not null it is resized to D x T and set to the
  // gradient. Throws std::invalid_argument on a size mismatch.
  double Eval(const Eigen::Ref<const Eigen::MatrixXd>& x, Eigen::MatrixXd* grad) const;
  // H += weight * (Hessian or its PSD approximation) at x. H must be D x T sized.
  void AddHessian(const Eigen::Ref<const Eigen::MatrixXd>& x, double weight,
                  BlockTridiagonal* H) const;
  // True when AddHessian adds the exact Hessian (tests check it against finite differences).
  virtual bool HessianIsExact() const = 0;
  // Number of joints this cost expects, or -1 for any.
  virtual int ExpectedDof() const { return -1; }
  // True when the cost couples every waypoint (its banded AddHessian can only be a metric) and
  // gives its curvature as a dense PSD matrix (AddDenseHessian): the planner then declares a
  // dense Hessian structure (core/motion_descriptors.h measured why).
  virtual bool HasDenseHessian() const { return false; }
  // H += weight * (a PSD Hessian approximation) at x, dense: H is (D T) x (D T), waypoint-major.
  // By default the block-tridiagonal AddHessian's.
  void AddDenseHessian(const Eigen::Ref<const Eigen::MatrixXd>& x, double weight,
                       Eigen::MatrixXd* H) const;
  virtual std::string Describe() const = 0;

 private:
  virtual double DoEval(const Eigen::Ref<const Eigen::MatrixXd>& x,
                        Eigen::MatrixXd* grad) const = 0;
  virtual void DoAddHessian(const Eigen::Ref<const Eigen::MatrixXd>& x, double weight,
                            BlockTridiagonal* H) const = 0;
  virtual void DoAddDenseHessian(const Eigen::Ref<const Eigen::MatrixXd>& x, double weight,
                                 Eigen::MatrixXd* H) const;
  void CheckSize(const Eigen::Ref<const Eigen::MatrixXd>& x) const;
};

// The PSD part of a symmetric matrix: its negative eigenvalues set to 0.
Eigen::MatrixXd PsdPart(const Eigen::MatrixXd& symmetric);

// H += weight * the PSD part of cost's Hessian at x (dense, (D T) x (D T)): forward
// differences (h = 1e-6 rad) of the exact gradient, D T + 1 evaluations, symmetrized, negative
// eigenvalues set to 0. For costs whose curvature couples every waypoint through normalizers
// that no closed form keeps PSD (the neural cost's motion inputs).
void AddDifferencedHessian(const Cost& cost, const Eigen::Ref<const Eigen::MatrixXd>& x,
                           double weight, Eigen::MatrixXd* H);

// Eq. 2: C_ssd(x) = sum_{t=0}^{T-2} ||x[t+1] - x[t]||^2 (rad^2). Exact constant Hessian.
class SsdCost final : public Cost {
 public:
  bool HessianIsExact() const override { return true; }
  std::string Describe() const override { return "ssd"; }

 private:
  double DoEval(const Eigen::Ref<const Eigen::MatrixXd>& x, Eigen::MatrixXd* grad) const override;
  void DoAddHessian(const Eigen::Ref<const Eigen::MatrixXd>& x, double weight,
                    BlockTridiagonal* H) const override;
};

// A named, weighted sum of costs: C(x) = sum_i w_i C_i(x), e.g. {"style", 1}, {"ssd", lambda}.
class WeightedSumCost final : public Cost {
 public:
  struct Term {
    std::string name;
    std::shared_ptr<const Cost> cost;
    double weight;
    bool base = false;
  };
  // Throws std::invalid_argument on a duplicate name, a null cost, a non-finite weight or a
  // second base term. The base term (SSD beside a style cost) is the well-posed one that the
  // planner's continuation starts from (core/planning/optimizer.h).
  void AddCost(const std::string& name, std::shared_ptr<const Cost> cost, double weight,
               bool base = false);
  const std::vector<Term>& terms() const { return terms_; }
  const Term* base() const;  // null when no term is the base
  // Unweighted value of each term at x, in the order they were added.
  std::vector<double> TermValues(const Eigen::Ref<const Eigen::MatrixXd>& x) const;
  bool HessianIsExact() const override;
  int ExpectedDof() const override;
  bool HasDenseHessian() const override;  // any term's
  std::string Describe() const override;

 private:
  double DoEval(const Eigen::Ref<const Eigen::MatrixXd>& x, Eigen::MatrixXd* grad) const override;
  void DoAddHessian(const Eigen::Ref<const Eigen::MatrixXd>& x, double weight,
                    BlockTridiagonal* H) const override;
  void DoAddDenseHessian(const Eigen::Ref<const Eigen::MatrixXd>& x, double weight,
                         Eigen::MatrixXd* H) const override;
  std::vector<Term> terms_;
};

}  // namespace stylecost
