#include "core/optimizer.h"

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>
#include <IpTNLPAdapter.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <sstream>

#include "core/error.h"
#include "core/ik.h"
#include "core/interpolation.h"
#if STYLECOST_CONDENSED_KKT
#include "core/kkt_solver.h"
#include "core/third_party/ipopt/IpAlgBuilder.hpp"
#endif

namespace stylecost {

const char* ToString(SolveStatus s) {
  switch (s) {
    case SolveStatus::kSuccess:
      return "success";
    case SolveStatus::kInvalidInput:
      return "invalid_input";
    case SolveStatus::kInfeasible:
      return "infeasible";
    case SolveStatus::kIterationLimit:
      return "iteration_limit";
    case SolveStatus::kPathInCollision:
      return "path_in_collision";
    case SolveStatus::kSolverError:
      return "solver_error";
  }
  return "unknown";
}

const char* PlannerOptions::DefaultLinearSolver() {
#if STYLECOST_CONDENSED_KKT
  return "condensed";
#else
  return "mumps";
#endif
}

std::string PlannerOptions::Validate() const {
#if STYLECOST_CONDENSED_KKT
  if (linear_solver != "condensed" && linear_solver != "mumps")
    return "linear_solver: expected condensed or mumps, got '" + linear_solver + "'";
#else
  if (linear_solver != "mumps")
    return "linear_solver: expected mumps (this build has no condensed solver: Ipopt is not "
           "3.11.9), got '" +
           linear_solver + "'";
#endif
  if (!(path.margin >= 0)) return "path.margin: must be >= 0 m";
  if (!(path.cap_distance > path.margin)) return "path.cap_distance: must exceed path.margin";
  if (path.samples_per_segment < 2) return "path.samples_per_segment: must be >= 2";
  if (max_iterations < 1) return "max_iterations: must be >= 1";
  if (iterations_per_waypoint < 1) return "iterations_per_waypoint: must be >= 1";
  if (!(tolerance > 0)) return "tolerance: must be > 0";
  if (!(dense_check_spacing > 0)) return "dense_check_spacing: must be > 0 m";
  if (!(guess_check_spacing > 0)) return "guess_check_spacing: must be > 0 m";
  if (!(guess_screen_factor >= 1)) return "guess_screen_factor: must be >= 1";
  if (max_refinements < 0) return "max_refinements: must be >= 0";
  return "";
}

namespace {

using Ipopt::Index;
using Ipopt::Number;

class TrajectoryNlp : public Ipopt::TNLP {
 public:
  TrajectoryNlp(const WeightedSumCost& cost, const PathConstraints& cons, CollisionChecker* checker,
                const RobotModel& robot, const Eigen::MatrixXd& x0, bool constraint_hessian)
      : cost_(cost),
        cons_(cons),
        checker_(checker),
        robot_(robot),
        x_(x0),
        best_(x0),
        D_(static_cast<int>(x0.rows())),
        T_(static_cast<int>(x0.cols())),
        H_(D_, T_),
        use_constraint_hessian_(constraint_hessian) {}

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
  // neighbours, a collision row couples the window x[s-1..s+2].
  static constexpr int kBand = 3;
  int NumHessianNonzeros() const {
    const int I = T_ - 2;
    int nnz = I * D_ * (D_ + 1) / 2;
    for (int o = 1; o <= kBand; ++o) nnz += std::max(0, I - o) * D_ * D_;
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
        for (int o = 1; o <= kBand && i + o < I; ++o)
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
    cost_.AddHessian(x_, obj_factor, &H_);
    Hd_.setZero(n, n);
    for (int i = 0; i < I; ++i) {
      Hd_.block(i * D_, i * D_, D_, D_) = H_.diag[i + 1];
      if (i + 1 < I) Hd_.block((i + 1) * D_, i * D_, D_, D_) = H_.lower[i + 1];
    }
    if (use_constraint_hessian_) {
      lambda_ = Eigen::Map<const Eigen::VectorXd>(lambda, m);
      cons_.AddHessian(x_, checker_, lambda_, Hd_);
    }
    for (int i = 0; i < I; ++i) {
      for (int r = 0; r < D_; ++r)
        for (int c = 0; c <= r; ++c) values[k++] = Hd_(i * D_ + r, i * D_ + c);
      for (int o = 1; o <= kBand && i + o < I; ++o)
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
  const PathConstraints& cons_;
  CollisionChecker* checker_;
  const RobotModel& robot_;
  Eigen::MatrixXd x_, best_, grad_;
  int D_, T_;
  BlockTridiagonal H_;
  Eigen::MatrixXd Hd_;
  Eigen::VectorXd g_, jac_, lambda_;
  bool use_constraint_hessian_ = true;
  double eval_s_ = 0;  // time spent in our callbacks (cost, constraints, Hessian)
  struct Timer {
    explicit Timer(double* acc) : acc_(acc), t0_(std::chrono::steady_clock::now()) {}
    ~Timer() {
      *acc_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
    }
    double* acc_;
    std::chrono::steady_clock::time_point t0_;
  };
  bool have_g_ = false;
};

std::string Fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

}  // namespace

struct Planner::IpoptState {
  ::Ipopt::SmartPtr<::Ipopt::IpoptApplication> app;
  bool initialized = false;
};

Planner::Planner(const CollisionWorld& world, const PlannerOptions& options)
    : world_(world), options_(options), checker_(world), ipopt_(std::make_unique<IpoptState>()) {
  const std::string err = options.Validate();
  if (!err.empty()) throw InputError("planner options: " + err);
}

Planner::~Planner() = default;

std::vector<std::string> Planner::Contacts(const Eigen::VectorXd& q, double threshold) {
  checker_.SetConfiguration(q);
  return checker_.PairsCloserThan(threshold);
}

PathCheck Planner::CheckPath(const Eigen::Ref<const Eigen::MatrixXd>& x, double spacing,
                             Eigen::VectorXd* per_pair, Eigen::VectorXd* per_joint, double cap,
                             double stop_below) {
  PathCheck out;
  out.min_clearance = cap;
  const int T = static_cast<int>(x.cols());
  const RobotModel& r = world_.robot;
  const int P = static_cast<int>(world_.pairs.size());
  const int na = static_cast<int>(r.shapes.size());
  Eigen::VectorXd pp = Eigen::VectorXd::Constant(P, cap);
  Eigen::VectorXd pj = Eigen::VectorXd::Constant(r.dof(), 1e9);
  std::vector<Eigen::Isometry3d> last(na);
  // Conservative advancement: a pair whose distance was d at its last evaluation, with every
  // point of its shapes moved by at most `moved` since (the sum of both shapes' step travels;
  // an obstacle does not move), is still >= d - moved apart. While that bound exceeds the
  // pair's smallest distance so far it cannot lower it, so it is not evaluated. The results
  // equal those of evaluating every pair.
  std::vector<double> bound(P, -1e9), moved(P, 0.0), shape_travel(na, 0.0);
  auto check = [&](double tau) {
    const Eigen::VectorXd q = PathPoint(x, tau);
    for (int j = 0; j < r.dof(); ++j) {
      const double room = std::min(q[j] - r.lower[j], r.upper[j] - q[j]);
      pj[j] = std::min(pj[j], room);
      if (-room > out.max_limit_violation) {
        out.max_limit_violation = -room;
        out.limit_joint = r.joint_names[j];
      }
    }
    for (int p = 0; p < P; ++p) {
      const auto& pr = world_.pairs[p];
      moved[p] += shape_travel[pr[0]] + (pr[1] < na ? shape_travel[pr[1]] : 0.0);
      if (options_.check_skipping && bound[p] - moved[p] > pp[p] + 1e-12) continue;
      double lb;
      const PairDistance d = checker_.Distance(p, pp[p], &lb);
      bound[p] = lb;
      moved[p] = 0.0;
      if (d.capped || d.distance >= pp[p]) continue;
      pp[p] = d.distance;
      if (d.distance < out.min_clearance) {
        out.min_clearance = d.distance;
        out.closest_pair = world_.PairName(p);
        out.closest_phase = tau;
      }
    }
    for (int i = 0; i < na; ++i) last[i] = checker_.shape_pose(i);
  };
  // Largest travel of any point of each arm shape from the last checked pose (m): centre
  // travel plus rotation angle times the shape's bounding radius; returns the largest.
  auto travel = [&]() {
    double m = 0;
    for (int i = 0; i < na; ++i) {
      const Eigen::Isometry3d& X = checker_.shape_pose(i);
      const double angle = Eigen::AngleAxisd(X.linear() * last[i].linear().transpose()).angle();
      shape_travel[i] =
          (X.translation() - last[i].translation()).norm() + angle * r.shapes[i].BoundingRadius();
      m = std::max(m, shape_travel[i]);
    }
    return m;
  };
  checker_.SetConfiguration(PathPoint(x, 0.0));
  check(0.0);
  double tau = 0.0, step = 0.125;
  const double end = T - 1;
  while (tau < end) {
    double next = std::min(end, tau + step);
    checker_.SetConfiguration(PathPoint(x, next));
    double m = travel();
    while (m > spacing && next - tau > 1e-4) {  // too far: halve the step
      step *= 0.5;
      next = std::min(end, tau + step);
      checker_.SetConfiguration(PathPoint(x, next));
      m = travel();
    }
    check(next);
    tau = next;
    if (out.min_clearance < stop_below) break;
    if (m < 0.5 * spacing) step *= 1.5;
  }
  if (per_pair) *per_pair = pp;
  if (per_joint) *per_joint = pj;
  return out;
}

SolveResult Planner::Plan(const WeightedSumCost& cost, const Eigen::VectorXd& start,
                          const Eigen::VectorXd& goal, int T, double duration,
                          const std::string& what, Trajectory* out,
                          const Eigen::MatrixXd* initial) {
  const auto t0 = std::chrono::steady_clock::now();
  const uint64_t q0 = checker_.fcl_queries();
  mu_ = options_.mu_init;
  SolveResult res = PlanOnce(cost, start, goal, T, duration, what, out, initial);
  std::mt19937_64 rng(options_.restart_seed);
  int iterations = res.iterations;
  double eval = res.eval_time_s, check = res.check_time_s;
  mu_ = options_.restart_mu_init;
  for (int r = 0; r < options_.restarts; ++r) {
    if (res.ok() || res.status == SolveStatus::kInvalidInput) break;
    if (r == 0 && options_.restart_mu_init != options_.mu_init) {
      // The same start, with the more conservative barrier parameter.
      res = PlanOnce(cost, start, goal, T, duration, what, out, initial);
      iterations += res.iterations;
      eval += res.eval_time_s;
      check += res.check_time_s;
      res.restarts = 1;
      continue;
    }
    Eigen::VectorXd dir(start.size());
    for (int j = 0; j < dir.size(); ++j) dir[j] = std::normal_distribution<double>()(rng);
    dir *= options_.restart_size / dir.norm();
    Eigen::MatrixXd x0 = initial ? *initial : StraightLine(start, goal, T);
    for (int t = 1; t + 1 < T; ++t) x0.col(t) += std::sin(M_PI * t / (T - 1)) * dir;
    x0 = x0.cwiseMax(world_.robot.lower.replicate(1, T))
             .cwiseMin(world_.robot.upper.replicate(1, T));
    res = PlanOnce(cost, start, goal, T, duration, what, out, &x0);
    iterations += res.iterations;
    eval += res.eval_time_s;
    check += res.check_time_s;
    res.restarts = r + 1;
  }
  mu_ = 0;
  res.iterations = iterations;
  res.eval_time_s = eval;
  res.check_time_s = check;
  res.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  res.fcl_queries = checker_.fcl_queries() - q0;
  if (res.restarts > 0)
    res.message += " (after " + std::to_string(res.restarts) + " restart" +
                   (res.restarts > 1 ? "s" : "") + ")";
  return res;
}

Eigen::MatrixXd Planner::InitialGuess(const Eigen::VectorXd& start, const Eigen::VectorXd& goal,
                                      int T, Eigen::VectorXd* per_pair,
                                      Eigen::VectorXd* per_joint) {
  const Eigen::MatrixXd line = StraightLine(start, goal, T);
  const RobotModel& r = world_.robot;
  // The straight line's check is complete (no early stop): it serves row selection if kept.
  double best = CheckPath(line, options_.guess_check_spacing, per_pair, per_joint).min_clearance;
  Eigen::MatrixXd out = line;
  if (best >= options_.path.margin || options_.guess_bend <= 0) return out;
  // The straight line collides: try it bent (sin(pi t / (T - 1)) profile) along each joint
  // with less than a full turn of range, both ways, and keep the clearest. A candidate's check
  // stops once it falls below the best so far; the best one's is complete. A coarse pass
  // (guess_screen_factor times the spacing) first rejects candidates that already dip below
  // the best.
  Eigen::VectorXd pp, pj;
  auto candidate_clearance = [&](const Eigen::MatrixXd& x) {
    if (options_.guess_screen_factor > 1 &&
        CheckPath(x, options_.guess_screen_factor * options_.guess_check_spacing, nullptr, nullptr,
                  0.3, best)
                .min_clearance <= best)
      return -1e9;
    return CheckPath(x, options_.guess_check_spacing, &pp, &pj, 0.3, best).min_clearance;
  };
  for (int j = 0; j < r.dof(); ++j) {
    if (!(r.upper[j] - r.lower[j] < 2 * M_PI)) continue;
    for (double sign : {1.0, -1.0}) {
      Eigen::MatrixXd x = line;
      for (int t = 1; t + 1 < T; ++t)
        x(j, t) = std::clamp(x(j, t) + sign * options_.guess_bend * std::sin(M_PI * t / (T - 1)),
                             r.lower[j], r.upper[j]);
      const double c = candidate_clearance(x);
      if (c > best) {  // then the check did not stop early: it serves row selection
        best = c;
        out = x;
        *per_pair = pp;
        *per_joint = pj;
      }
    }
  }
  // Reaching into or out of something: approach the goal (and leave the start) along the hand's
  // pointing axis, through a configuration backed off by guess_approach metres (by IK).
  if (options_.guess_approach > 0 && T >= 4) {
    auto backed_off = [&](const Eigen::VectorXd& q, Eigen::VectorXd* out_q) {
      KinematicsData kin;
      kin.Compute(r, q);
      const Eigen::Isometry3d X = kin.EePose(r);
      EeTarget tg;
      tg.position = X.translation() - options_.guess_approach * X.linear().col(2);
      tg.orientation = Eigen::Quaterniond(X.linear());
      std::mt19937_64 rng(options_.restart_seed);
      IkOptions io;
      io.max_attempts = 1;  // from q only: stay on the same branch
      io.min_clearance = 0.0;
      const IkResult ik = SolveIk(&checker_, tg, q, &rng, io);
      *out_q = ik.q;
      return ik.success;
    };
    Eigen::VectorXd pre_goal, post_start;
    const bool has_pre = backed_off(goal, &pre_goal);
    const bool has_post = backed_off(start, &post_start);
    for (int variant = 0; variant < 2; ++variant) {
      if (!has_pre || (variant == 1 && !has_post)) continue;
      // Piecewise straight in joint space: [start ->] (post_start ->) pre_goal -> goal.
      std::vector<Eigen::VectorXd> via{start};
      if (variant == 1) via.push_back(post_start);
      via.push_back(pre_goal);
      via.push_back(goal);
      std::vector<double> len(via.size(), 0.0);
      for (size_t i = 1; i < via.size(); ++i) len[i] = len[i - 1] + (via[i] - via[i - 1]).norm();
      if (len.back() <= 0) continue;
      Eigen::MatrixXd x(r.dof(), T);
      for (int t = 0; t < T; ++t) {
        const double at = len.back() * t / (T - 1);
        size_t i = 1;
        while (i + 1 < via.size() && len[i] < at) ++i;
        const double seg = std::max(1e-12, len[i] - len[i - 1]);
        const double a = std::clamp((at - len[i - 1]) / seg, 0.0, 1.0);
        x.col(t) = (1 - a) * via[i - 1] + a * via[i];
      }
      const double c = candidate_clearance(x);
      if (c > best) {
        best = c;
        out = x;
        *per_pair = pp;
        *per_joint = pj;
      }
    }
  }
  return out;
}

SolveResult Planner::PlanOnce(const WeightedSumCost& cost, const Eigen::VectorXd& start,
                              const Eigen::VectorXd& goal, int T, double duration,
                              const std::string& what, Trajectory* out,
                              const Eigen::MatrixXd* initial) {
  const auto t0 = std::chrono::steady_clock::now();
  SolveResult res;
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  const RobotModel& robot = world_.robot;
  const int D = robot.dof();
  auto fail_input = [&](const std::string& msg) {
    res.status = SolveStatus::kInvalidInput;
    res.message = msg;
    res.wall_time_s = elapsed();
    return res;
  };
  if (T < 3) return fail_input(what + ": T must be >= 3, got " + std::to_string(T));
  if (!(duration > 0)) return fail_input(what + ": duration must be > 0 s");
  try {
    robot.CheckLimits(start, what + ": start");
    robot.CheckLimits(goal, what + ": goal");
  } catch (const InputError& e) {
    return fail_input(e.what());
  }
  for (const auto& [name, q] : {std::pair{"start", start}, std::pair{"goal", goal}}) {
    const auto contacts = Contacts(q, 0.0);
    if (!contacts.empty()) {
      std::string m = what + ": " + name + " configuration is in collision:";
      for (const auto& c : contacts) m += " " + c + ";";
      return fail_input(m + " move it or fix the task file");
    }
  }
  auto since = [](std::chrono::steady_clock::time_point a) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count();
  };
  auto tc = std::chrono::steady_clock::now();
  Eigen::VectorXd guess_pp, guess_pj;
  Eigen::MatrixXd x = initial ? *initial : InitialGuess(start, goal, T, &guess_pp, &guess_pj);
  const bool guess_checked = !initial;
  if (x.rows() != D || x.cols() != T)
    return fail_input(what + ": initial guess has the wrong size");
  x.col(0) = start;
  x.col(T - 1) = goal;
  const Eigen::MatrixXd x_init = x;

  // Clearance of each pair at start and goal, so rows touching them stay feasible.
  const int P = static_cast<int>(world_.pairs.size());
  Eigen::VectorXd cs(P), cg(P);
  checker_.SetConfiguration(start);
  for (int p = 0; p < P; ++p) cs[p] = checker_.Distance(p).distance;
  checker_.SetConfiguration(goal);
  for (int p = 0; p < P; ++p) cg[p] = checker_.Distance(p).distance;
  const bool relaxed = cs.minCoeff() < options_.path.margin || cg.minCoeff() < options_.path.margin;

  PathConstraintOptions popt = options_.path;
  Ipopt::ApplicationReturnStatus st = Ipopt::Internal_Error;
  // Rows for the pairs and joints that can matter along the initial path.
  std::vector<char> psel(P, 0), jsel(D, 0);
  {
    Eigen::VectorXd pp = guess_pp, pj = guess_pj;
    if (!guess_checked) CheckPath(x, options_.guess_check_spacing, &pp, &pj);
    for (int p = 0; p < P; ++p)
      psel[p] = pp[p] < options_.select_distance || cs[p] < options_.select_distance ||
                cg[p] < options_.select_distance;
    for (int j = 0; j < D; ++j) jsel[j] = pj[j] < options_.select_limit_distance;
  }
  res.check_time_s += since(tc);
  int refinements = 0;
  for (int round = 0; round < options_.max_selection_rounds + options_.max_refinements; ++round) {
    PathConstraints cons(world_, T, popt, &psel, &jsel);
    cons.RelaxEndRows(cs, cg);
    cons.RelaxEndLimitRows(start, goal);
    Ipopt::SmartPtr<TrajectoryNlp> nlp =
        new TrajectoryNlp(cost, cons, &checker_, robot, x, options_.constraint_hessian);
    if (Ipopt::IsNull(ipopt_->app)) {
      ipopt_->app = IpoptApplicationFactory();
      ipopt_->app->RethrowNonIpoptException(true);
    }
    Ipopt::IpoptApplication* app = Ipopt::GetRawPtr(ipopt_->app);
    auto& o = *app->Options();
    o.SetIntegerValue("print_level", options_.print_level);
    o.SetStringValue("sb", "yes");
    o.SetIntegerValue("max_iter",
                      std::min(options_.max_iterations, options_.iterations_per_waypoint * T));
    o.SetNumericValue("tol", options_.tolerance);
    o.SetNumericValue("acceptable_tol", options_.acceptable_tolerance);
    o.SetIntegerValue("acceptable_iter", 3);
    o.SetNumericValue("constr_viol_tol", 1e-5);
    o.SetNumericValue("acceptable_constr_viol_tol", 1e-4);
    o.SetNumericValue("acceptable_obj_change_tol", 1e-5);
    o.SetNumericValue("max_cpu_time", options_.max_cpu_time_s);
    o.SetStringValue("mu_strategy", "monotone");
    o.SetNumericValue("bound_relax_factor", 0.0);
    o.SetNumericValue("mu_init", mu_ > 0 ? mu_ : options_.mu_init);
    if (!ipopt_->initialized && app->Initialize("") != Ipopt::Solve_Succeeded) {
      res.status = SolveStatus::kSolverError;
      res.message = what + ": Ipopt failed to initialize";
      res.wall_time_s = elapsed();
      return res;
    }
    ipopt_->initialized = true;
#if STYLECOST_CONDENSED_KKT
    if (options_.linear_solver == "condensed") {
      o.SetStringValue("linear_solver", "custom");
      Ipopt::SmartPtr<Ipopt::AugSystemSolver> kkt = new CondensedKktSolver;
      Ipopt::SmartPtr<Ipopt::AlgorithmBuilder> builder = new Ipopt::AlgorithmBuilder(kkt);
      Ipopt::SmartPtr<Ipopt::NLP> adapter =
          new Ipopt::TNLPAdapter(Ipopt::GetRawPtr(nlp), Ipopt::ConstPtr(app->Jnlst()));
      st = app->OptimizeNLP(adapter, builder);
    } else {
      o.SetStringValue("linear_solver", "mumps");
      st = app->OptimizeTNLP(nlp);
    }
#else
    st = app->OptimizeTNLP(nlp);
#endif
    auto stats = app->Statistics();
    if (IsValid(stats)) res.iterations += stats->IterationCount();
    x = nlp->solution();
    res.eval_time_s += nlp->eval_seconds();
    res.samples_per_segment = popt.samples_per_segment;
    res.pairs_used = cons.num_pairs_used();
    res.constraint_rows = cons.num_rows();
    res.jacobian_nonzeros = cons.num_nonzeros();
    res.rounds = round + 1;
    Eigen::VectorXd g;
    cons.Eval(x, &checker_, &g, nullptr);
    res.max_constraint_violation = 0;
    for (int r = 0; r < cons.num_rows(); ++r)
      res.max_constraint_violation =
          std::max({res.max_constraint_violation, cons.lower()[r] - g[r], g[r] - cons.upper()[r]});
    Eigen::VectorXd pp, pj;
    tc = std::chrono::steady_clock::now();
    res.check = CheckPath(x, options_.dense_check_spacing, &pp, &pj);
    res.check_time_s += since(tc);
    const bool converged = st == Ipopt::Solve_Succeeded || st == Ipopt::Solved_To_Acceptable_Level;
    if (!converged) break;
    // Pairs or joints without rows that came close: add them and go on from here.
    bool grew = false;
    double new_clearance = 1e9;
    for (int p = 0; p < P; ++p)
      if (!psel[p] && pp[p] < popt.cap_distance) {
        psel[p] = grew = true;
        new_clearance = std::min(new_clearance, pp[p]);
      }
    // Resume from here only if the newly added pairs are clear; a path through an obstacle
    // that had no rows is a poor start: begin again from the initial guess.
    if (grew && new_clearance < popt.margin) x = x_init;
    for (int j = 0; j < D; ++j)
      if (!jsel[j] && pj[j] < 0.5 * options_.select_limit_distance) jsel[j] = grew = true;
    if (grew && round + 1 < options_.max_selection_rounds) continue;
    const bool dips = res.check.min_clearance < 0.5 * popt.margin;
    const bool overshoots = res.check.max_limit_violation > 1e-6;
    if ((!dips && !overshoots) || refinements >= options_.max_refinements) break;
    ++refinements;
    // The path dips towards an obstacle or past a joint limit between samples: sample densely.
    popt.samples_per_segment *= 2;
  }
  switch (st) {
    case Ipopt::Solve_Succeeded:
      res.solver_status = "Solve_Succeeded";
      break;
    case Ipopt::Solved_To_Acceptable_Level:
      res.solver_status = "Solved_To_Acceptable_Level";
      break;
    case Ipopt::Infeasible_Problem_Detected:
      res.solver_status = "Infeasible_Problem_Detected";
      break;
    case Ipopt::Maximum_Iterations_Exceeded:
      res.solver_status = "Maximum_Iterations_Exceeded";
      break;
    case Ipopt::Maximum_CpuTime_Exceeded:
      res.solver_status = "Maximum_CpuTime_Exceeded";
      break;
    case Ipopt::Restoration_Failed:
      res.solver_status = "Restoration_Failed";
      break;
    case Ipopt::Search_Direction_Becomes_Too_Small:
      res.solver_status = "Search_Direction_Becomes_Too_Small";
      break;
    default:
      res.solver_status = "Ipopt_status_" + std::to_string(static_cast<int>(st));
  }
  if (out) {
    out->waypoints = x;
    out->duration = duration;
  }
  res.cost = cost.Eval(x, nullptr);
  const auto tv = cost.TermValues(x);
  for (size_t i = 0; i < tv.size(); ++i) res.cost_terms.emplace_back(cost.terms()[i].name, tv[i]);

  const bool converged =
      st == Ipopt::Solve_Succeeded || st == Ipopt::Solved_To_Acceptable_Level ||
      (st == Ipopt::Search_Direction_Becomes_Too_Small && res.max_constraint_violation < 1e-6);
  const bool limits_ok = res.check.max_limit_violation <= 1e-6;
  const bool clear = res.check.min_clearance >= 0.0;
  std::ostringstream msg;
  if (converged && clear && limits_ok) {
    res.status = SolveStatus::kSuccess;
    msg << what << ": solved in " << res.iterations << " iterations; min clearance "
        << Fmt("%.3f", res.check.min_clearance) << " m (" << res.check.closest_pair << ")";
    if (relaxed) msg << "; start or goal is closer than the margin, end segments relaxed";
  } else if (converged && !clear) {
    res.status = SolveStatus::kPathInCollision;
    msg << what << ": the solver converged but the path penetrates " << res.check.closest_pair
        << " by " << Fmt("%.3f", -res.check.min_clearance) << " m at phase "
        << Fmt("%.2f", res.check.closest_phase)
        << "; raise path.samples_per_segment or the number of waypoints T";
  } else if (converged) {
    res.status = SolveStatus::kPathInCollision;
    msg << what << ": joint " << res.check.limit_joint << " leaves its range by "
        << Fmt("%.4f", res.check.max_limit_violation) << " rad between waypoints";
  } else if (st == Ipopt::Infeasible_Problem_Detected || st == Ipopt::Restoration_Failed) {
    res.status = SolveStatus::kInfeasible;
    msg << what << ": no collision-free path found (" << res.solver_status << "); closest pair "
        << res.check.closest_pair << " at " << Fmt("%.3f", res.check.min_clearance)
        << " m; try another start/goal, a smaller margin, more waypoints or an initial guess "
           "that goes around the obstacle";
  } else if (st == Ipopt::Maximum_Iterations_Exceeded || st == Ipopt::Maximum_CpuTime_Exceeded) {
    res.status = SolveStatus::kIterationLimit;
    msg << what << ": stopped at the iteration/time limit (" << res.solver_status
        << "), constraint violation " << Fmt("%.2e", res.max_constraint_violation)
        << "; raise max_iterations or simplify the problem";
  } else {
    res.status = SolveStatus::kSolverError;
    msg << what << ": Ipopt returned " << res.solver_status;
  }
  res.message = msg.str();
  res.wall_time_s = elapsed();
  return res;
}

}  // namespace stylecost
