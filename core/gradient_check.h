// The one finite-difference checker for every cost and constraint (central differences).
#pragma once

#include <Eigen/Core>
#include <functional>
#include <string>

#include "core/cost.h"

namespace stylecost {

struct GradientCheck {
  double max_abs_error = 0;  // max |analytic - numeric| over all entries
  double max_rel_error = 0;  // max |a - n| / max(1, |n|)
  int worst_row = -1, worst_col = -1;
  bool Passed(double tol) const { return max_rel_error <= tol; }
  std::string Describe() const;
};

// f(x, J): value (m) at x (n); if J is not null also the m x n Jacobian.
using VectorFunction = std::function<Eigen::VectorXd(const Eigen::VectorXd&, Eigen::MatrixXd*)>;

// Compares the analytic Jacobian of f at x against central differences with step h.
GradientCheck CheckJacobian(const VectorFunction& f, const Eigen::VectorXd& x, double h = 1e-6);

// A cost's gradient at x (D x T); with check_hessian, also its Hessian (when exact) against
// differences of the gradient.
GradientCheck CheckCostGradient(const Cost& cost, const Eigen::MatrixXd& x, double h = 1e-6);
GradientCheck CheckCostHessian(const Cost& cost, const Eigen::MatrixXd& x, double h = 1e-5);

}  // namespace stylecost
