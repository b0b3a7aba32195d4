#include "core/gradient_check.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace stylecost {

std::string GradientCheck::Describe() const {
  std::ostringstream os;
  os << "max abs error " << max_abs_error << ", max rel error " << max_rel_error << " at ("
     << worst_row << ", " << worst_col << ")";
  return os.str();
}

GradientCheck CheckJacobian(const VectorFunction& f, const Eigen::VectorXd& x, double h) {
  Eigen::MatrixXd J;
  const Eigen::VectorXd f0 = f(x, &J);
  GradientCheck out;
  Eigen::VectorXd xp = x, xm = x;
  for (int c = 0; c < x.size(); ++c) {
    xp[c] = x[c] + h;
    xm[c] = x[c] - h;
    const Eigen::VectorXd num = (f(xp, nullptr) - f(xm, nullptr)) / (2 * h);
    xp[c] = xm[c] = x[c];
    for (int r = 0; r < f0.size(); ++r) {
      const double a = std::abs(J(r, c) - num[r]);
      const double rel = a / std::max(1.0, std::abs(num[r]));
      if (rel > out.max_rel_error) {
        out.max_rel_error = rel;
        out.worst_row = r;
        out.worst_col = c;
      }
      out.max_abs_error = std::max(out.max_abs_error, a);
    }
  }
  return out;
}

GradientCheck CheckCostGradient(const Cost& cost, const Eigen::MatrixXd& x, double h) {
  const int D = static_cast<int>(x.rows()), T = static_cast<int>(x.cols());
  VectorFunction f = [&](const Eigen::VectorXd& v, Eigen::MatrixXd* J) {
    const Eigen::Map<const Eigen::MatrixXd> xm(v.data(), D, T);
    Eigen::MatrixXd g;
    Eigen::VectorXd val(1);
    val[0] = cost.Eval(xm, J ? &g : nullptr);
    if (J) *J = Eigen::Map<Eigen::RowVectorXd>(g.data(), D * T);
    return val;
  };
  return CheckJacobian(f, Eigen::Map<const Eigen::VectorXd>(x.data(), D * T), h);
}

GradientCheck CheckCostHessian(const Cost& cost, const Eigen::MatrixXd& x, double h) {
  const int D = static_cast<int>(x.rows()), T = static_cast<int>(x.cols());
  VectorFunction f = [&](const Eigen::VectorXd& v, Eigen::MatrixXd* J) {
    const Eigen::Map<const Eigen::MatrixXd> xm(v.data(), D, T);
    Eigen::MatrixXd g;
    cost.Eval(xm, &g);
    if (J) {
      BlockTridiagonal H(D, T);
      cost.AddHessian(xm, 1.0, &H);
      *J = H.ToDense();  // waypoint-major, the same order as the column-major vector of x
    }
    return Eigen::VectorXd(Eigen::Map<Eigen::VectorXd>(g.data(), D * T));
  };
  return CheckJacobian(f, Eigen::Map<const Eigen::VectorXd>(x.data(), D * T), h);
}

}  // namespace stylecost
