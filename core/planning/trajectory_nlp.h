// The trajectory optimization problem as Ipopt sees it (internal to core/planning): variables
// are the interior waypoints (waypoint-major), the objective is the weighted cost, rows are the
// path constraints; exact gradients, and a Hessian of the cost (plus, optionally, the collision
// rows' curvature). When a cost term couples every waypoint (Cost::HasDenseHessian), the
// Hessian's structure is the whole lower triangle (n = D (T - 2) = 56 at T = 10, so the dense
// factorization costs little against the cost's own evaluation).
#pragma once

#include <IpTNLP.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <limits>

#include "core/collision/collision.h"
#include "core/cost.h"
#include "core/planning/constraints.h"

namespace stylecost {

using Ipopt::Index;
using Ipopt::Number;

// When a solve has converged as far as it can: Stop() is told each iterate of Ipopt's regular
// mode in order (objective, primal infeasibility, barrier parameter); true: stop here. It stops
// at a feasible iterate (infeasibility <= feasible_tol) once the last `iterations` iterates, all
// at one barrier parameter <= max_mu and none violating more than window_tol, have objectives
// within rel_tol * max(1, |f|) of each other (the current one is then within that of the best
// of them) and turning up and down at a third of their steps. An optimum on a kink of a collision
// row (a box's face on a table: the nearest points jump between its corners) meets no KKT
// tolerance; Ipopt zigzags there with the objective settled. An objective still moving (descending,
// oscillating by more, or creeping one way as a linearly converging solve does) never stops.
class StallRule {
 public:
  struct Options {
    int iterations = 0;  // 0: never stop
    double rel_tol = 1e-4;
    double feasible_tol = 1e-5;  // the stopping iterate's infeasibility (m or rad)
    double window_tol = 1e-3;    // every iterate of the window's
    double max_mu = 1e-4;
  };
  explicit StallRule(const Options& o) : o_(o) {}
  bool Stop(double f, double inf_pr, double mu) {
    if (o_.iterations <= 0) return false;
    if (inf_pr > o_.window_tol || mu > o_.max_mu * (1 + 1e-9) || mu != mu_) window_.clear();
    mu_ = mu;
    if (inf_pr > o_.window_tol || mu > o_.max_mu * (1 + 1e-9)) return false;
    window_.push_back(f);
    if (static_cast<int>(window_.size()) > o_.iterations) window_.pop_front();
    if (static_cast<int>(window_.size()) < o_.iterations || inf_pr > o_.feasible_tol) return false;
    const auto [lo, hi] = std::minmax_element(window_.begin(), window_.end());
    if (*hi - *lo > o_.rel_tol * std::max(1.0, std::abs(f))) return false;
    // A zigzag, not a steady crawl: the objective turns (rises after falling or the reverse, or
    // stands still)
    // at a third of the window's steps. A solve converging linearly moves one way throughout.
    int turns = 0;
    for (size_t k = 2; k < window_.size(); ++k)
      turns += (window_[k] - window_[k - 1]) * (window_[k - 1] - window_[k - 2]) <= 0;
    stalled_ = 3 * turns >= o_.iterations;
    return stalled_;
  }
  // Ipopt left regular mode (restoration): the window starts again.
  void Reset() { window_.clear(); }
  bool stalled() const { return stalled_; }

 private:
  Options o_;
  std::deque<double> window_;  // objectives of the window's iterates
  double mu_ = -1;
  bool stalled_ = false;
};

class TrajectoryNlp : public Ipopt::TNLP {
 public:
  TrajectoryNlp(const WeightedSumCost& cost, const PathConstraints& cons, CollisionChecker* checker,
                const RobotModel& robot, const Eigen::MatrixXd& x0, bool constraint_hessian,
                double damping = 0)
      : cost_(cost),
        cons_(cons),
        checker_(checker),
        robot_(robot),
        x_(x0),
        best_(x0),
        D_(static_cast<int>(x0.rows())),
        T_(static_cast<int>(x0.cols())),
        H_(D_, T_),
        use_constraint_hessian_(constraint_hessian),
        damping_(damping) {
    for (const auto& t : cost_.terms()) dense_ = dense_ || t.cost->HasDenseHessian();
    band_ = dense_ ? std::max(0, T_ - 3) : kBand;
  }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac, Index& nnz_h,
                    IndexStyleEnum& style) override {
    n = D_ * (T_ - 2);
    m = cons_.num_rows();
    nnz_jac = cons_.num_nonzeros();
    nnz_h = NumHessianNonzeros();
    style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* xl, Number* xu, Index m, Number* gl, Number* gu) override {
    for (int i = 0; i < T_ - 2; ++i)
      for (int j = 0; j < D_; ++j) {
        xl[i * D_ + j] = std::isfinite(robot_.lower[j]) ? robot_.lower[j] : -2e19;
        xu[i * D_ + j] = std::isfinite(robot_.upper[j]) ? robot_.upper[j] : 2e19;
      }
    for (int r = 0; r < m; ++r) {
      gl[r] = std::isfinite(cons_.lower()[r]) ? cons_.lower()[r] : -2e19;
      gu[r] = std::isfinite(cons_.upper()[r]) ? cons_.upper()[r] : 2e19;
    }
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number*, Number*, Index,
                          bool init_lambda, Number*) override {
    if (init_z || init_lambda) return false;
    for (int i = 0; i < T_ - 2; ++i)
      for (int j = 0; j < D_; ++j) x[i * D_ + j] = x_(j, i + 1);
    return true;
  }

  bool eval_f(Index n, const Number* z, bool new_x, Number& f) override {
    Timer timer(&eval_s_);
    Load(z);
    f = cost_.Eval(x_, nullptr);
    return std::isfinite(f);
  }

  bool eval_grad_f(Index n, const Number* z, bool new_x, Number* grad) override {
    Timer timer(&eval_s_);
    Load(z);
    cost_.Eval(x_, &grad_);
    for (int i = 0; i < T_ - 2; ++i)
      for (int j = 0; j < D_; ++j) grad[i * D_ + j] = grad_(j, i + 1);
    return grad_.allFinite();
  }

  bool eval_g(Index n, const Number* z, bool new_x, Index m, Number* g) override {
    Timer timer(&eval_s_);
    Load(z);
    UpdateConstraints();
    std::copy(g_.data(), g_.data() + m, g);
    return true;
  }

  bool eval_jac_g(Index n, const Number* z, bool new_x, Index m, Index nele, Index* iRow,
                  Index* jCol, Number* values) override {
    if (!values) {
      std::copy(cons_.jac_rows().begin(), cons_.jac_rows().end(), iRow);
      std::copy(cons_.jac_cols().begin(), cons_.jac_cols().end(), jCol);
      return true;
    }
    Timer timer(&eval_s_);
    Load(z);
    UpdateConstraints();
    std::copy(jac_.data(), jac_.data() + nele, values);
    return true;
  }

  // Lower triangle of the interior-waypoint blocks (i + o, i), o = 0..3: the cost couples
  // neighbours, a collision row couples the window x[s-1..s+2]; every block with a dense term.
  static constexpr int kBand = 3;
  int NumHessianNonzeros() const {
    const int I = T_ - 2;
    int nnz = I * D_ * (D_ + 1) / 2;
    for (int o = 1; o <= band_; ++o) nnz += std::max(0, I - o) * D_ * D_;
    return nnz;
  }

  bool eval_h(Index n, const Number* z, bool new_x, Number obj_factor, Index m,
              const Number* lambda, bool new_lambda, Index nele, Index* iRow, Index* jCol,
              Number* values) override {
    const int I = T_ - 2;
    int k = 0;
    if (!values) {
      for (int i = 0; i < I; ++i) {
        for (int r = 0; r < D_; ++r)
          for (int c = 0; c <= r; ++c) {
            iRow[k] = i * D_ + r;
            jCol[k++] = i * D_ + c;
          }
        for (int o = 1; o <= band_ && i + o < I; ++o)
          for (int r = 0; r < D_; ++r)
            for (int c = 0; c < D_; ++c) {
              iRow[k] = (i + o) * D_ + r;
              jCol[k++] = i * D_ + c;
            }
      }
      return true;
    }
    Timer timer(&eval_s_);
    Load(z);
    H_.SetZero();
    for (const auto& t : cost_.terms())
      if (!t.cost->HasDenseHessian()) t.cost->AddHessian(x_, obj_factor * t.weight, &H_);
    // Damping in the smoothness metric A (SSD's Hessian): shorter, smooth Newton steps.
    if (damping_ > 0) SsdCost().AddHessian(x_, obj_factor * damping_, &H_);
    Hd_.setZero(n, n);
    for (int i = 0; i < I; ++i) {
      Hd_.block(i * D_, i * D_, D_, D_) = H_.diag[i + 1];
      if (i + 1 < I) Hd_.block((i + 1) * D_, i * D_, D_, D_) = H_.lower[i + 1];
    }
    for (const auto& t : cost_.terms()) {
      if (!t.cost->HasDenseHessian()) continue;
      Hfull_.setZero(D_ * T_, D_ * T_);
      t.cost->AddDenseHessian(x_, obj_factor * t.weight, &Hfull_);
      Hd_ += Hfull_.block(D_, D_, n, n);
    }
    if (use_constraint_hessian_) {
      lambda_ = Eigen::Map<const Eigen::VectorXd>(lambda, m);
      cons_.AddHessian(x_, checker_, lambda_, Hd_);
    }
    for (int i = 0; i < I; ++i) {
      for (int r = 0; r < D_; ++r)
        for (int c = 0; c <= r; ++c) values[k++] = Hd_(i * D_ + r, i * D_ + c);
      for (int o = 1; o <= band_ && i + o < I; ++o)
        for (int r = 0; r < D_; ++r)
          for (int c = 0; c < D_; ++c) values[k++] = Hd_((i + o) * D_ + r, i * D_ + c);
    }
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn status, Index n, const Number* z, const Number*,
                         const Number*, Index m, const Number* g, const Number*, Number obj,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    Load(z);
    best_ = x_;
  }

  // Stops a solve that has stalled (see StallRule); 0 iterations: never.
  void SetStall(const StallRule& rule) { stall_ = rule; }
  bool stalled() const { return stall_.stalled(); }

  bool intermediate_callback(Ipopt::AlgorithmMode mode, Index, Number obj_value, Number inf_pr,
                             Number /*inf_du*/, Number mu, Number, Number, Number, Number, Index,
                             const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    if (mode != Ipopt::RegularMode) {
      stall_.Reset();
      return true;
    }
    return !stall_.Stop(obj_value, inf_pr, mu);
  }

  const Eigen::MatrixXd& solution() const { return best_; }
  double eval_seconds() const { return eval_s_; }

 private:
  void Load(const Number* z) {
    bool same = have_g_;
    for (int i = 0; i < T_ - 2; ++i)
      for (int j = 0; j < D_; ++j) {
        const double v = z[i * D_ + j];
        if (x_(j, i + 1) != v) {
          x_(j, i + 1) = v;
          same = false;
        }
      }
    if (!same) have_g_ = false;
  }
  void UpdateConstraints() {
    if (have_g_) return;
    cons_.Eval(x_, checker_, &g_, &jac_);
    have_g_ = true;
  }

  const WeightedSumCost& cost_;

 public:
  const WeightedSumCost& cost() const { return cost_; }

 private:
  const PathConstraints& cons_;
  CollisionChecker* checker_;
  const RobotModel& robot_;
  Eigen::MatrixXd x_, best_, grad_;
  int D_, T_;
  BlockTridiagonal H_;
  Eigen::MatrixXd Hd_, Hfull_;
  Eigen::VectorXd g_, jac_, lambda_;
  bool use_constraint_hessian_ = true;
  bool dense_ = false;  // a term has a dense Hessian
  int band_ = kBand;    // off-diagonal blocks in the Hessian's structure
  double damping_ = 0;  // weight of A added to the Lagrangian Hessian (times obj_factor)
  double eval_s_ = 0;   // time spent in our callbacks (cost, constraints, Hessian)
  struct Timer {
    explicit Timer(double* acc) : acc_(acc), t0_(std::chrono::steady_clock::now()) {}
    ~Timer() {
      *acc_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
    }
    double* acc_;
    std::chrono::steady_clock::time_point t0_;
  };
  bool have_g_ = false;
  StallRule stall_{StallRule::Options{}};
};

}  // namespace stylecost
