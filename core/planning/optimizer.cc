#include "core/planning/optimizer.h"

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>
#include <IpTNLPAdapter.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <random>
#include <sstream>

#include "core/collision/ik.h"
#include "core/collision/safe_pairs.h"
#include "core/error.h"
#include "core/interpolation.h"
#include "core/planning/trajectory_nlp.h"
#if STYLECOST_CONDENSED_KKT
#include "core/planning/kkt_solver.h"
#include "core/planning/third_party/ipopt/IpAlgBuilder.hpp"
#endif

namespace stylecost {

// Ipopt's MUMPS interface is not thread-safe (two planners solving at once crashed in the
// Python GIL test): MUMPS solves are serialized. The condensed solver has no shared state.
static std::mutex& MumpsMutex() {
  static std::mutex m;
  return m;
}

namespace {

// Ipopt's constr_viol_tol here; also the violation below which an iterate counts as feasible
// for the stall stop (PlannerOptions::stall_iterations).
constexpr double kStallFeasible = 1e-5;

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
  checker_.set_closed_form(options.closed_form_distances);
  never_close_.assign(world.pairs.size(), 0);
  if (options.prove_safe_pairs) {
    SafePairOptions safe;
    safe.clearance = options.path.margin + 1e-3;
    never_close_ = PairsNeverWithin(world, safe);
  }
}

Planner::~Planner() = default;

std::vector<std::string> Planner::Contacts(const Eigen::VectorXd& q, double threshold) {
  checker_.SetConfiguration(q);
  return checker_.PairsCloserThan(threshold);
}

std::vector<Planner::Attempt> Planner::Ladder(const Problem& p) const {
  using A = Attempt;
  const double damp = options_.restart_damping;
  std::vector<A> out{{A::Phase::kFirst, A::Guess::kGiven, options_.mu_init, 0.0}};
  // Restarts: the same start damped, then also with the conservative barrier parameter, then
  // from perturbed guesses.
  for (int r = 0; r < options_.restarts; ++r)
    out.push_back({A::Phase::kRestart, r > 1 ? A::Guess::kPerturbed : A::Guess::kGiven,
                   r == 0 ? options_.mu_init : options_.restart_mu_init, damp});
  // A continuation from the base term's optimum (SSD's), the other terms ramped up (damped).
  if (options_.continuation && p.cost->base() && p.cost->terms().size() > 1)
    for (const double scale : {0.0, 0.25, 0.5, 1.0})
      out.push_back({A::Phase::kContinuation, A::Guess::kChained, options_.mu_init, damp, false,
                     scale, scale == 1.0});
  // Last of all: the first attempt again (undamped, the same guess) with the whole budget.
  if (options_.long_solve && options_.max_iterations > options_.iterations_per_waypoint * p.T)
    out.push_back({A::Phase::kLongSolve, A::Guess::kGiven, options_.mu_init, 0.0, true});
  return out;
}

SolveResult Planner::Plan(const WeightedSumCost& cost, const Eigen::VectorXd& start,
                          const Eigen::VectorXd& goal, int T, double duration,
                          const std::string& what, Trajectory* out,
                          const Eigen::MatrixXd* initial) {
  using A = Attempt;
  const auto t0 = std::chrono::steady_clock::now();
  const uint64_t q0 = checker_.fcl_queries(), n0 = checker_.narrow_queries();
  const Problem problem{&cost, &start, &goal, T, duration, &what};
  std::mt19937_64 rng(options_.restart_seed);
  SolveResult res;
  int iterations = 0, restarts = 0;  // the totals over every attempt
  double eval = 0, check = 0;
  bool continued = false, long_solve = false;
  Eigen::MatrixXd perturbed, chained;  // the guesses attempts make
  bool have_chained = false;
  for (const A& a : Ladder(problem)) {
    if (a.phase != A::Phase::kFirst && (res.ok() || res.status == SolveStatus::kInvalidInput))
      break;
    const Eigen::MatrixXd* guess = initial;
    if (a.guess == A::Guess::kPerturbed) {
      Eigen::VectorXd dir(start.size());
      for (int j = 0; j < dir.size(); ++j) dir[j] = std::normal_distribution<double>()(rng);
      dir *= options_.restart_size / dir.norm();
      perturbed = initial ? *initial : StraightLine(start, goal, T);
      for (int t = 1; t + 1 < T; ++t) perturbed.col(t) += std::sin(M_PI * t / (T - 1)) * dir;
      perturbed = perturbed.cwiseMax(world_.robot.lower.replicate(1, T))
                      .cwiseMin(world_.robot.upper.replicate(1, T));
      guess = &perturbed;
    } else if (a.guess == A::Guess::kChained && have_chained) {
      guess = &chained;
    }
    WeightedSumCost scaled;  // the continuation's stage: the other terms' weights scaled
    Problem p = problem;
    if (a.phase == A::Phase::kContinuation) {
      for (const auto& t : cost.terms())
        scaled.AddCost(t.name, t.cost, &t == cost.base() ? t.weight : a.style_scale * t.weight,
                       &t == cost.base());
      p.cost = &scaled;
    }
    // The first attempt and the restarts write the result; the others only when they plan.
    Trajectory trial;
    const bool direct = a.phase == A::Phase::kFirst || a.phase == A::Phase::kRestart;
    const SolveResult rs = PlanOnce(p, a, guess, direct ? out : &trial);
    iterations += rs.iterations;
    eval += rs.eval_time_s;
    check += rs.check_time_s;
    switch (a.phase) {
      case A::Phase::kFirst:
        res = rs;
        break;
      case A::Phase::kRestart:
        res = rs;
        restarts += 1;
        break;
      case A::Phase::kContinuation:
        continued = true;
        if (rs.ok()) {  // the next stage starts from the last one that planned
          chained = trial.waypoints;
          have_chained = true;
        }
        break;
      case A::Phase::kLongSolve:
        long_solve = true;
        break;
    }
    if (rs.ok() && (a.phase == A::Phase::kLongSolve || a.last_stage)) {
      res = rs;
      if (out) *out = trial;
    }
  }
  res.restarts = restarts;
  res.iterations = iterations;
  res.eval_time_s = eval;
  res.check_time_s = check;
  res.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  res.fcl_queries = checker_.fcl_queries() - q0;
  res.narrow_queries = checker_.narrow_queries() - n0;
  if (res.restarts > 0 || continued || long_solve) {
    std::string how = std::to_string(res.restarts) + " restart" + (res.restarts != 1 ? "s" : "");
    if (continued)
      how += std::string(long_solve ? ", " : " and ") + "a continuation from SSD's optimum";
    if (long_solve)
      how += " and a solve of up to " + std::to_string(options_.max_iterations) + " iterations";
    res.message += " (after " + how + ")";
  }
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

namespace {

double Since(std::chrono::steady_clock::time_point a) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count();
}

const char* IpoptStatusName(Ipopt::ApplicationReturnStatus st) {
  switch (st) {
    case Ipopt::Solve_Succeeded:
      return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level:
      return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected:
      return "Infeasible_Problem_Detected";
    case Ipopt::Maximum_Iterations_Exceeded:
      return "Maximum_Iterations_Exceeded";
    case Ipopt::Maximum_CpuTime_Exceeded:
      return "Maximum_CpuTime_Exceeded";
    case Ipopt::Restoration_Failed:
      return "Restoration_Failed";
    case Ipopt::Search_Direction_Becomes_Too_Small:
      return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Invalid_Number_Detected:
      return "Invalid_Number_Detected";
    default:
      return nullptr;
  }
}

// The outcome as a status and a message a person can act on.
void Classify(Ipopt::ApplicationReturnStatus st, bool relaxed, const std::string& what,
              SolveResult* res) {
  const char* name = IpoptStatusName(st);
  res->solver_status = name ? name : "Ipopt_status_" + std::to_string(static_cast<int>(st));
  const bool converged =
      st == Ipopt::Solve_Succeeded || st == Ipopt::Solved_To_Acceptable_Level ||
      (st == Ipopt::Search_Direction_Becomes_Too_Small && res->max_constraint_violation < 1e-6);
  const PathCheck& c = res->check;
  const bool limits_ok = c.max_limit_violation <= 1e-6;
  const bool clear = c.min_clearance >= 0.0;
  std::ostringstream msg;
  if (converged && clear && limits_ok) {
    res->status = SolveStatus::kSuccess;
    msg << what << ": solved in " << res->iterations << " iterations; min clearance "
        << Fmt("%.3f", c.min_clearance) << " m (" << c.closest_pair << ")";
    if (relaxed) msg << "; start or goal is closer than the margin, end segments relaxed";
  } else if (converged && !clear) {
    res->status = SolveStatus::kPathInCollision;
    msg << what << ": the solver converged but the path penetrates " << c.closest_pair << " by "
        << Fmt("%.3f", -c.min_clearance) << " m at phase " << Fmt("%.2f", c.closest_phase)
        << "; raise path.samples_per_segment or the number of waypoints T";
  } else if (converged) {
    res->status = SolveStatus::kPathInCollision;
    msg << what << ": joint " << c.limit_joint << " leaves its range by "
        << Fmt("%.4f", c.max_limit_violation) << " rad between waypoints";
  } else if (st == Ipopt::Infeasible_Problem_Detected || st == Ipopt::Restoration_Failed) {
    res->status = SolveStatus::kInfeasible;
    msg << what << ": no collision-free path found (" << res->solver_status << "); closest pair "
        << c.closest_pair << " at " << Fmt("%.3f", c.min_clearance)
        << " m; try another start/goal, a smaller margin, more waypoints or an initial guess "
           "that goes around the obstacle";
  } else if (st == Ipopt::Maximum_Iterations_Exceeded || st == Ipopt::Maximum_CpuTime_Exceeded) {
    res->status = SolveStatus::kIterationLimit;
    msg << what << ": stopped at the iteration/time limit (" << res->solver_status
        << "), constraint violation " << Fmt("%.2e", res->max_constraint_violation)
        << "; raise max_iterations or simplify the problem";
  } else if (st == Ipopt::Invalid_Number_Detected) {
    res->status = SolveStatus::kSolverError;
    msg << what << ": the cost or its gradient is not finite (NaN or inf) at an iterate ("
        << res->solver_status << "); check the cost's weights or parameters";
  } else {
    res->status = SolveStatus::kSolverError;
    msg << what << ": Ipopt returned " << res->solver_status;
  }
  res->message = msg.str();
}

// The figures of one solve round: iterations, evaluation time, rows, violation at the samples.
void RecordRound(const TrajectoryNlp& nlp, const PathConstraints& cons, const Eigen::MatrixXd& x,
                 int samples, int round, CollisionChecker* checker, SolveResult* res) {
  res->eval_time_s += nlp.eval_seconds();
  res->samples_per_segment = samples;
  res->pairs_used = cons.num_pairs_used();
  res->constraint_rows = cons.num_rows();
  res->jacobian_nonzeros = cons.num_nonzeros();
  res->rounds = round + 1;
  Eigen::VectorXd g;
  cons.Eval(x, checker, &g, nullptr);
  res->max_constraint_violation = 0;
  for (int r = 0; r < cons.num_rows(); ++r)
    res->max_constraint_violation =
        std::max({res->max_constraint_violation, cons.lower()[r] - g[r], g[r] - cons.upper()[r]});
}

}  // namespace

// Which pairs and joints get rows: those that can matter along the path.
struct RowSelection {
  std::vector<char> pairs, joints;
  Eigen::VectorXd start_clearance, goal_clearance;  // per pair, m
  bool relaxed = false;  // start or goal closer than the margin: their rows are relaxed
};

std::string Planner::CheckEndpoints(const Eigen::VectorXd& start, const Eigen::VectorXd& goal,
                                    int T, double duration, const std::string& what) {
  if (T < 3) return what + ": T must be >= 3, got " + std::to_string(T);
  if (!(duration > 0)) return what + ": duration must be > 0 s";
  try {
    world_.robot.CheckLimits(start, what + ": start");
    world_.robot.CheckLimits(goal, what + ": goal");
  } catch (const InputError& e) {
    return e.what();
  }
  for (const auto& [name, q] : {std::pair{"start", start}, std::pair{"goal", goal}}) {
    const auto contacts = Contacts(q, 0.0);
    if (contacts.empty()) continue;
    std::string m = what + ": " + name + " configuration is in collision:";
    for (const auto& c : contacts) m += " " + c + ";";
    return m + " move it or fix the task file";
  }
  return "";
}

RowSelection Planner::SelectRows(const Eigen::MatrixXd& x, const Eigen::VectorXd* guess_pp,
                                 const Eigen::VectorXd* guess_pj) {
  const int P = static_cast<int>(world_.pairs.size()), D = world_.robot.dof();
  RowSelection s;
  // Clearance of each pair at start and goal, so rows touching them stay feasible.
  s.start_clearance.resize(P);
  s.goal_clearance.resize(P);
  checker_.SetConfiguration(x.col(0));
  for (int p = 0; p < P; ++p) s.start_clearance[p] = checker_.Distance(p).distance;
  checker_.SetConfiguration(x.col(x.cols() - 1));
  for (int p = 0; p < P; ++p) s.goal_clearance[p] = checker_.Distance(p).distance;
  const double margin = options_.path.margin;
  s.relaxed = s.start_clearance.minCoeff() < margin || s.goal_clearance.minCoeff() < margin;
  Eigen::VectorXd pp, pj;
  if (guess_pp) {
    pp = *guess_pp;
    pj = *guess_pj;
  } else {
    CheckPath(x, options_.guess_check_spacing, &pp, &pj);
  }
  const double sel = options_.select_distance;
  s.pairs.assign(P, 0);
  s.joints.assign(D, 0);
  for (int p = 0; p < P; ++p)
    s.pairs[p] = !never_close_[p] &&
                 (pp[p] < sel || s.start_clearance[p] < sel || s.goal_clearance[p] < sel);
  for (int j = 0; j < D; ++j) s.joints[j] = pj[j] < options_.select_limit_distance;
  return s;
}

int Planner::RunIpopt(TrajectoryNlp* nlp, int T, double mu, std::string* error, bool full_budget) {
  if (Ipopt::IsNull(ipopt_->app)) {
    ipopt_->app = IpoptApplicationFactory();
    ipopt_->app->RethrowNonIpoptException(true);
  }
  Ipopt::IpoptApplication* app = Ipopt::GetRawPtr(ipopt_->app);
  auto& o = *app->Options();
  o.SetIntegerValue("print_level", options_.print_level);
  o.SetStringValue("sb", "yes");
  o.SetIntegerValue("max_iter", full_budget ? options_.max_iterations
                                            : std::min(options_.max_iterations,
                                                       options_.iterations_per_waypoint * T));
  o.SetNumericValue("tol", options_.tolerance);
  o.SetNumericValue("acceptable_tol", options_.acceptable_tolerance);
  o.SetIntegerValue("acceptable_iter", 3);
  o.SetNumericValue("constr_viol_tol", kStallFeasible);
  o.SetNumericValue("acceptable_constr_viol_tol", 1e-4);
  o.SetNumericValue("acceptable_obj_change_tol", 1e-5);
  o.SetNumericValue("max_cpu_time", options_.max_cpu_time_s);
  o.SetStringValue("mu_strategy", "monotone");
  o.SetNumericValue("bound_relax_factor", 0.0);
  o.SetNumericValue("mu_init", mu);
  o.SetNumericValue("theta_max_fact", options_.max_violation_factor);
  if (!ipopt_->initialized && app->Initialize("") != Ipopt::Solve_Succeeded) {
    *error = "Ipopt failed to initialize";
    return Ipopt::Internal_Error;
  }
  ipopt_->initialized = true;
  Ipopt::SmartPtr<Ipopt::TNLP> tnlp = nlp;
  Ipopt::ApplicationReturnStatus st;
#if STYLECOST_CONDENSED_KKT
  if (options_.linear_solver == "condensed") {
    o.SetStringValue("linear_solver", "custom");
    Ipopt::SmartPtr<Ipopt::AugSystemSolver> kkt = new CondensedKktSolver;
    Ipopt::SmartPtr<Ipopt::AlgorithmBuilder> builder = new Ipopt::AlgorithmBuilder(kkt);
    Ipopt::SmartPtr<Ipopt::NLP> adapter =
        new Ipopt::TNLPAdapter(Ipopt::GetRawPtr(tnlp), Ipopt::ConstPtr(app->Jnlst()));
    st = app->OptimizeNLP(adapter, builder);
  } else {
    o.SetStringValue("linear_solver", "mumps");
    std::lock_guard<std::mutex> lock(MumpsMutex());
    st = app->OptimizeTNLP(tnlp);
  }
#else
  std::lock_guard<std::mutex> lock(MumpsMutex());
  st = app->OptimizeTNLP(tnlp);
#endif
  return st;
}

// Solves, then checks the path densely; adds rows for pairs or joints that came close without
// them and resumes, or re-solves with denser samples where the path dips between samples.
SolveResult Planner::PlanOnce(const Problem& p, const Attempt& a, const Eigen::MatrixXd* initial,
                              Trajectory* out) {
  const WeightedSumCost& cost = *p.cost;
  const Eigen::VectorXd& start = *p.start;
  const Eigen::VectorXd& goal = *p.goal;
  const int T = p.T;
  const double duration = p.duration, mu = a.mu, damping = a.damping;
  const std::string& what = *p.what;
  const bool full_budget = a.full_budget;
  const auto t0 = std::chrono::steady_clock::now();
  SolveResult res;
  auto fail = [&](SolveStatus status, const std::string& msg) {
    res.status = status;
    res.message = msg;
    res.wall_time_s = Since(t0);
    return res;
  };
  const std::string bad = CheckEndpoints(start, goal, T, duration, what);
  if (!bad.empty()) return fail(SolveStatus::kInvalidInput, bad);
  const int D = world_.robot.dof(), P = static_cast<int>(world_.pairs.size());
  auto tc = std::chrono::steady_clock::now();
  Eigen::VectorXd guess_pp, guess_pj;
  Eigen::MatrixXd x = initial ? *initial : InitialGuess(start, goal, T, &guess_pp, &guess_pj);
  if (x.rows() != D || x.cols() != T)
    return fail(SolveStatus::kInvalidInput, what + ": initial guess has the wrong size");
  x.col(0) = start;
  x.col(T - 1) = goal;
  const Eigen::MatrixXd x_init = x;
  RowSelection sel = SelectRows(x, initial ? nullptr : &guess_pp, initial ? nullptr : &guess_pj);
  res.check_time_s += Since(tc);
  PathConstraintOptions popt = options_.path;
  Ipopt::ApplicationReturnStatus st = Ipopt::Internal_Error;
  int refinements = 0;
  for (int round = 0; round < options_.max_selection_rounds + options_.max_refinements; ++round) {
    PathConstraints cons(world_, T, popt, &sel.pairs, &sel.joints);
    cons.RelaxEndRows(sel.start_clearance, sel.goal_clearance);
    cons.RelaxEndLimitRows(start, goal);
    Ipopt::SmartPtr<TrajectoryNlp> nlp = new TrajectoryNlp(cost, cons, &checker_, world_.robot, x,
                                                           options_.constraint_hessian, damping);
    StallRule::Options stall;
    stall.iterations = options_.stall_iterations;
    stall.rel_tol = options_.stall_tolerance;
    stall.feasible_tol = kStallFeasible;
    nlp->SetStall(StallRule(stall));
    std::string error;
    st = static_cast<Ipopt::ApplicationReturnStatus>(
        RunIpopt(Ipopt::GetRawPtr(nlp), T, mu, &error, full_budget));
    if (!error.empty()) return fail(SolveStatus::kSolverError, what + ": " + error);
    res.stalled = st == Ipopt::User_Requested_Stop && nlp->stalled();
    if (res.stalled) st = Ipopt::Solved_To_Acceptable_Level;  // converged as far as it can
    auto stats = ipopt_->app->Statistics();
    if (IsValid(stats)) res.iterations += stats->IterationCount();
    x = nlp->solution();
    RecordRound(*nlp, cons, x, popt.samples_per_segment, round, &checker_, &res);
    Eigen::VectorXd pp, pj;
    tc = std::chrono::steady_clock::now();
    res.check = CheckPath(x, options_.dense_check_spacing, &pp, &pj);
    res.check_time_s += Since(tc);
    if (st != Ipopt::Solve_Succeeded && st != Ipopt::Solved_To_Acceptable_Level) break;
    // Pairs or joints without rows that came close: add them and go on from here.
    bool grew = false;
    double new_clearance = 1e9;
    for (int p = 0; p < P; ++p)
      if (!sel.pairs[p] && !never_close_[p] && pp[p] < popt.cap_distance) {
        sel.pairs[p] = grew = true;
        new_clearance = std::min(new_clearance, pp[p]);
      }
    // Resume from here only if the newly added pairs are clear; a path through an obstacle
    // that had no rows is a poor start: begin again from the initial guess.
    if (grew && new_clearance < popt.margin) x = x_init;
    for (int j = 0; j < D; ++j)
      if (!sel.joints[j] && pj[j] < 0.5 * options_.select_limit_distance)
        sel.joints[j] = grew = true;
    if (grew && round + 1 < options_.max_selection_rounds) continue;
    const bool dips = res.check.min_clearance < 0.5 * popt.margin;
    const bool overshoots = res.check.max_limit_violation > 1e-6;
    if ((!dips && !overshoots) || refinements >= options_.max_refinements) break;
    ++refinements;
    // The path dips towards an obstacle or past a joint limit between samples: sample densely.
    // The soft-min of a segment's K + 1 samples lies up to tau log(K + 1) below their minimum;
    // tau shrinks so that this bound stays where it was. Else twice the samples ask more of a
    // pair whose distance the path cannot change: the Panda's link2/link4 at 2.73 cm everywhere
    // was 2.18 cm for 4 samples, 1.95 cm for 7, below the 2 cm margin (restoration failed).
    popt.softmin_temperature *=
        std::log(popt.samples_per_segment + 1.0) / std::log(2.0 * popt.samples_per_segment + 1.0);
    popt.samples_per_segment *= 2;
  }
  if (out) {
    out->waypoints = x;
    out->duration = duration;
  }
  res.cost = cost.Eval(x, nullptr);
  const auto tv = cost.TermValues(x);
  for (size_t i = 0; i < tv.size(); ++i) res.cost_terms.emplace_back(cost.terms()[i].name, tv[i]);
  Classify(st, sel.relaxed, what, &res);
  if (res.stalled) {
    res.solver_status = "Stalled_At_Feasible_Point";
    if (res.ok())
      res.message += "; stalled: the objective stayed within " +
                     Fmt("%.0e", options_.stall_tolerance) + " (relative) for " +
                     std::to_string(options_.stall_iterations) + " iterations";
  }
  res.wall_time_s = Since(t0);
  return res;
}

}  // namespace stylecost
