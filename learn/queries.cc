#include "learn/queries.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/interpolation.h"

namespace stylecost {

Eigen::MatrixXd SmoothPerturbation(int D, int T, double norm, std::mt19937_64* rng) {
  if (T < 3) throw std::invalid_argument("SmoothPerturbation: T >= 3");
  const int n = T - 2;
  std::uniform_int_distribution<int> pick(0, n - 1);
  std::normal_distribution<double> g(0, 1);
  Eigen::MatrixXd delta = Eigen::MatrixXd::Zero(D, n);
  const int t = pick(*rng);
  Eigen::VectorXd dir(D);
  for (int j = 0; j < D; ++j) dir[j] = g(*rng);
  delta.col(t) = norm * dir.normalized();
  // A = tridiag(-1, 2, -1) (n x n), the same for every joint (SSD's Hessian / 2).
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    A(i, i) = 2;
    if (i + 1 < n) A(i, i + 1) = A(i + 1, i) = -1;
  }
  const Eigen::MatrixXd smooth = A.ldlt().solve(delta.transpose()).transpose();  // D x n
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(D, T);
  out.middleCols(1, n) = smooth * (norm / smooth.norm());
  return out;
}

Eigen::MatrixXd Retime(const Eigen::MatrixXd& x, double strength, std::mt19937_64* rng) {
  if (!(strength >= 0 && strength < 1)) throw std::invalid_argument("Retime: strength in [0, 1)");
  const int T = static_cast<int>(x.cols());
  std::uniform_real_distribution<double> u(-1, 1);
  double a[3], sum = 0;
  for (double& ak : a) sum += std::abs(ak = u(*rng));
  for (double& ak : a) ak *= sum > 0 ? strength / sum : 0;
  Eigen::MatrixXd out = x;
  for (int i = 1; i + 1 < T; ++i) {
    const double s = i / static_cast<double>(T - 1);
    double g = s;
    for (int k = 1; k <= 3; ++k) g += a[k - 1] * std::sin(M_PI * k * s) / (M_PI * k);
    out.col(i) = PathPoint(x, std::clamp(g, 0.0, 1.0) * (T - 1));
  }
  return out;
}

std::vector<Eigen::MatrixXd> Variations(const Eigen::MatrixXd& x0, int count, Planner* checker,
                                        const QueryOptions& o, std::mt19937_64* rng, int* redraws,
                                        bool active) {
  std::vector<Eigen::MatrixXd> out;
  int bad = 0;
  std::uniform_real_distribution<double> u(0, 1);
  for (int k = 0; k < count; ++k) {
    for (int draw = 0; draw < o.max_draws; ++draw) {
      Eigen::MatrixXd x =
          x0 + SmoothPerturbation(x0.rows(), x0.cols(), active ? o.pool_norm : o.norm, rng);
      if (active && o.retime > 0 && u(*rng) < o.retime) x = Retime(x, 0.2 + 0.6 * u(*rng), rng);
      const PathCheck c = checker->CheckPath(x, checker->options().dense_check_spacing, nullptr,
                                             nullptr, 0.3, o.clearance);
      if (c.max_limit_violation <= 0 && c.min_clearance >= o.clearance) {
        out.push_back(x);
        break;
      }
      ++bad;
    }
  }
  if (redraws) *redraws = bad;
  return out;
}

std::vector<std::pair<int, int>> QueryPairs(int variations) {
  std::vector<std::pair<int, int>> out;
  for (int k = 0; k < variations; ++k) out.push_back({k % 2 == 1 ? k : 0, k + 1});
  return out;
}

}  // namespace stylecost
