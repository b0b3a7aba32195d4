// Trajectory optimization (Eq. 1) with Ipopt: minimize a cost over the interior waypoints with
// start and goal fixed, joint limits as variable bounds, and the path constraints of
// core/constraints.h. Second-order information: the cost's block-tridiagonal Hessian (exact for
// SSD, Gauss-Newton for sums of squares) plus the collision rows' curvature; the pattern is
// fixed (interior-waypoint blocks up to three apart).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "core/collision/collision.h"
#include "core/cost.h"
#include "core/planning/constraints.h"
#include "core/trajectory.h"

namespace stylecost {

struct PlannerOptions {
  PathConstraintOptions path;
  int max_iterations = 300;  // per solve
  // Per attempt: min(max_iterations, iterations_per_waypoint * T). A solve that needs far more
  // than that is usually stuck (deep in an obstacle); a restart from a bent guess is cheaper.
  int iterations_per_waypoint = 8;
  // After a failed solve, up to `restarts` more: the same initial guess with restart_damping,
  // then also with restart_mu_init, then from the straight line bent by a smooth random offset
  // (sin(pi t / (T - 1)) times a random joint-space direction of norm restart_size rad),
  // drawn from restart_seed: deterministic.
  int restarts = 5;
  // Restarts add restart_damping * A to the Lagrangian Hessian, A being SSD's Hessian (the
  // smoothness metric of CHOMP and of the paper's perturbations): Newton steps become shorter
  // and smooth. Learned costs (the neural cost's Gauss-Newton Hessian, sharp velocity terms)
  // otherwise take long steps into obstacles or cycle at the iteration limit. The damping
  // changes the steps, not the problem: a damped solve converges to a KKT point of the same
  // cost. In units of the cost per rad^2, like lambda (SSD's weight). 0: no damping.
  double restart_damping = 1.0;
  // When every restart failed and the cost has a base term (SSD, WeightedSumCost::AddCost)
  // beside others: plan the base alone, then the other terms at 1/4, 1/2 and their full
  // weight, each from the last solution (damped). The result is that of the full cost; intermediate
  // stages only give its start.
  bool continuation = true;
  // When that failed too: the first attempt again (undamped, the same guess) with the whole
  // max_iterations. Some learned costs (a neural style term ~16x SSD) zigzag at a feasible
  // point, the objective settled to ~1e-5, and need ~100-300 iterations to meet the tolerance;
  // giving every attempt that budget would slow down the stuck ones that a restart fixes.
  bool long_solve = true;
  // A solve stops, converged, at a feasible iterate (Ipopt's primal infeasibility <= 1e-5) once
  // its last stall_iterations iterates (barrier parameter <= 1e-4, none violating more than
  // 1 mm or 1 mrad) have objectives within stall_tolerance (relative) of each other. An optimum
  // on a kink of a collision row (a box's face on a table: the nearest points jump between its
  // corners) never meets the KKT tolerance; Ipopt zigzags there with the objective settled, to
  // the iteration limit and down the fallbacks. The result says "stalled". 0: never.
  // 1e-3 (was 1e-4): learned neural costs also 2-cycle at collision rows with full steps, the
  // objective alternating ~3e-4 (relative) apart, to the 80-iteration cap and a restart; over
  // paper.yaml's seed 1 and 3 costs (12 costs x 3 tasks x 10 instances) 5.6% fewer iterations,
  // seed 3's sad_neural median 128/169/143 -> 72/125/92 ms, 2 of 360 plans > 0.1% costlier.
  int stall_iterations = 10;
  double stall_tolerance = 1e-3;
  // Ipopt's filter rejects trial points whose constraint violation (1-norm over the rows, m or
  // rad) exceeds max_violation_factor * max(1, the initial one) (Ipopt theta_max_fact, default
  // 1e4). From a feasible guess Ipopt's default let a neural sad cost's first full step put the
  // hand 7 cm into the table, where the rows' linearization could not lead it out (bench13's
  // handover: median 289 ms, 87% planned; with 0.3, 47 ms and all). 1 did about as well
  // (iterations within 5% on 2,700 plans of 3 robots and 31 costs), 0.3 slightly fewer on
  // place.
  double max_violation_factor = 0.3;
  // Without an initial guess: the straight line, or if it comes closer than the margin, the
  // clearest of it bent by guess_bend rad along each limited joint (path checked every
  // guess_check_spacing). 0 disables bending.
  double guess_bend = 0.5;
  double guess_check_spacing = 0.03;  // m
  // Candidates are first checked at this many times guess_check_spacing; those that come
  // closer than the best so far there are not checked finely (1: no coarse pass).
  double guess_screen_factor = 4.0;
  // Also try reaching the goal (and leaving the start) along the hand's pointing axis from
  // guess_approach metres back (0 disables).
  double guess_approach = 0.15;
  double restart_size = 0.8;
  uint64_t restart_seed = 1;
  // Ipopt tol (scaled KKT error). The collision rows' curvature is not in the Hessian, so the
  // last digits converge only linearly; planning needs ~1e-4, exactness tests ask for more.
  double tolerance = 1e-3;
  double acceptable_tolerance = 1e-2;  // Ipopt acceptable_tol (3 iterations in a row)
  double max_cpu_time_s = 30.0;        // Ipopt max_cpu_time, s; wall-clock seconds (ipopt_clock.cc)
  // Ipopt's initial barrier parameter. Ipopt's default 0.1 keeps the iterates far from active
  // collision rows for many iterations; 1e-4 (the initial guess is feasible or nearly so) cut
  // the median iterations of place at T = 10 from 48 to 17 and carry's from 21 to 13.
  double mu_init = 1e-4;
  // Restarts use Ipopt's default 0.1 (slower, more robust): the first restart retries the same
  // initial guess with it, the others start from random bends.
  double restart_mu_init = 0.1;
  int print_level = 0;  // Ipopt print_level (0: silent)
  // The KKT systems: "condensed" (core/kkt_solver.h: slacks and multipliers eliminated, banded
  // Cholesky; needs the Ipopt 3.11.9 this builds with) or "mumps" (Ipopt's sparse LDL').
  std::string linear_solver = DefaultLinearSolver();
  static const char* DefaultLinearSolver();
  // Add the collision rows' curvature to the Lagrangian Hessian (see PathConstraints::AddHessian);
  // false: the cost's Hessian only, as sequential convex methods do.
  bool constraint_hessian = true;
  // m between checked path points in the post-solve check: between two of them the clearance
  // can dip below the smaller of theirs by at most half of this.
  double dense_check_spacing = 0.01;
  // Path checks skip a pair while its distance at its last evaluation, less twice the travel
  // since, still exceeds its minimum so far (same results, fewer distance queries).
  bool check_skipping = true;
  // Arm capsules and spheres against spheres, capsules, boxes, cylinders and each other are
  // measured in closed form (exact, ~10x cheaper); false: FCL's GJK for every pair.
  bool closed_form_distances = true;
  // Self pairs proved never within margin + 1 mm over the joint limits
  // (core/collision/safe_pairs.h) get no rows; the dense path check still measures them.
  // SSD plans 11% faster on the Jaco with it, but it is off by default: with it on,
  // quickstart.yaml (seed 1) learns another sad_neural cost (planning shapes the queries) whose
  // held-out carry plan ends at the iteration limit (core/README.md).
  bool prove_safe_pairs = false;
  // If the dense check finds clearance below margin / 2, re-solve with twice the samples,
  // at most this many times.
  int max_refinements = 2;
  // Rows are built only for pairs that come within select_distance (m) along the initial path
  // and for joints within select_limit_distance (rad) of a limit. After a solve the dense check
  // looks at every pair and joint; if an unselected one came within the cap distance (or near a
  // limit), it is added and the solve resumes from the last iterate, up to max_selection_rounds.
  double select_distance = 0.15;
  double select_limit_distance = 0.3;
  int max_selection_rounds = 4;
  // Returns "" or what is wrong ("path.margin: must be >= 0").
  std::string Validate() const;

  template <class V>
  void Visit(V& v) {
    v.Map("path", path);
    v("max_iterations", max_iterations, Rule::AtLeast(1));
    v("iterations_per_waypoint", iterations_per_waypoint, Rule::AtLeast(1));
    v("restarts", restarts, Rule::AtLeast(0));
    v("guess_bend", guess_bend, Rule::NonNegative());
    v("guess_check_spacing", guess_check_spacing, Rule::Positive());
    v("guess_screen_factor", guess_screen_factor, Rule::AtLeast(1));
    v("guess_approach", guess_approach, Rule::NonNegative());
    v("restart_size", restart_size, Rule::NonNegative());
    v("restart_seed", restart_seed);
    v("tolerance", tolerance, Rule::Positive());
    v("acceptable_tolerance", acceptable_tolerance, Rule::Positive());
    v("max_cpu_time_s", max_cpu_time_s, Rule::Positive());
    v("mu_init", mu_init, Rule::Positive());
    v("restart_mu_init", restart_mu_init, Rule::Positive());
    v("restart_damping", restart_damping, Rule::NonNegative());
    v("continuation", continuation);
    v("long_solve", long_solve);
    v("stall_iterations", stall_iterations, Rule::AtLeast(0));
    v("stall_tolerance", stall_tolerance, Rule::Positive());
    v("max_violation_factor", max_violation_factor, Rule::Positive());
    v("print_level", print_level, Rule::AtLeast(0));
    v.OneOf("linear_solver", linear_solver, {"condensed", "mumps"});
    v("constraint_hessian", constraint_hessian);
    v("dense_check_spacing", dense_check_spacing, Rule::Positive());
    v("check_skipping", check_skipping);
    v("closed_form_distances", closed_form_distances);
    v("prove_safe_pairs", prove_safe_pairs);
    v("max_refinements", max_refinements, Rule::AtLeast(0));
    v("select_distance", select_distance, Rule::NonNegative());
    v("select_limit_distance", select_limit_distance, Rule::NonNegative());
    v("max_selection_rounds", max_selection_rounds, Rule::AtLeast(0));
  }
};

enum class SolveStatus {
  kSuccess,          // converged, collision-free along the dense path, within limits
  kInvalidInput,     // start/goal outside limits or in collision; nothing solved
  kInfeasible,       // Ipopt found no point satisfying the constraints
  kIterationLimit,   // iteration or time limit reached
  kPathInCollision,  // converged, but the dense check found a collision
  kSolverError,      // any other Ipopt failure
};
const char* ToString(SolveStatus s);

// The dense check of a path, independent of the solver's samples.
struct PathCheck {
  double min_clearance = 0;        // metres over all pairs and path points; < 0: penetration
  std::string closest_pair;        // pair attaining it
  double closest_phase = 0;        // tau in [0, T-1] where it is attained
  double max_limit_violation = 0;  // radians beyond a joint limit anywhere on the path (>= 0)
  std::string limit_joint;         // joint of the worst violation
};

struct SolveResult {
  SolveStatus status = SolveStatus::kSolverError;
  std::string solver_status;  // Ipopt's return code
  int iterations = 0;         // Ipopt iterations, summed over refinements
  double wall_time_s = 0;
  double eval_time_s = 0;   // of which in cost, constraint and Hessian evaluation,
  double check_time_s = 0;  // in path checks (initial guess, row selection, dense check);
                            // the rest is Ipopt itself (KKT solves, line search)
  double cost = 0;          // total weighted cost
  std::vector<std::pair<std::string, double>> cost_terms;  // unweighted value of each term
  double max_constraint_violation = 0;                     // at the solver's samples (m or rad)
  int samples_per_segment = 0;                             // used in the final solve
  int pairs_used = 0;       // pairs with collision rows in the final solve
  int constraint_rows = 0;  // rows (collision + path joint limits), final solve
  int jacobian_nonzeros = 0;
  int rounds = 0;        // solves (selection and refinement rounds)
  int restarts = 0;      // restarts after failed solves
  bool stalled = false;  // the last solve stopped on stall_iterations (see PlannerOptions)
  // Exact distance queries, all phases (a machine-independent work count), and those FCL made.
  uint64_t narrow_queries = 0, fcl_queries = 0;
  PathCheck check;
  std::string message;  // for a person: what happened and what to try
  bool ok() const { return status == SolveStatus::kSuccess; }
};
nlohmann::json ToJson(const SolveResult& r);  // a trajectory file's "result"

class TrajectoryNlp;  // core/planning/trajectory_nlp.h
struct RowSelection;

// Not thread-safe: make one Planner per thread (they may share a CollisionWorld).
class Planner {
 public:
  Planner(const CollisionWorld& world, const PlannerOptions& options);
  ~Planner();
  const PlannerOptions& options() const { return options_; }
  // Plans from start to goal with T waypoints. `what` names the problem in messages
  // ("carry/train_1"). initial (D x T) seeds the solve; default: the straight line.
  // Writes the trajectory (the last iterate, also on failure) into *out.
  SolveResult Plan(const WeightedSumCost& cost, const Eigen::VectorXd& start,
                   const Eigen::VectorXd& goal, int T, double duration, const std::string& what,
                   Trajectory* out, const Eigen::MatrixXd* initial = nullptr);
  // Dense check of the interpolated path of x (D x T) over all pairs and joints. Path points are
  // stepped adaptively so that no point of any arm shape moves more than `spacing` (m) between
  // two checked points (centre travel plus rotation angle times the shape's radius). Distances
  // above `cap` (m) are reported as `cap`. per_pair (may be null): each pair's minimum distance;
  // per_joint (may be null): each joint's minimum distance to its nearest limit (rad, < 0: beyond
  // it). Stops early once the clearance falls below stop_below (then the figures cover only the
  // path up to there).
  PathCheck CheckPath(const Eigen::Ref<const Eigen::MatrixXd>& x, double spacing,
                      Eigen::VectorXd* per_pair = nullptr, Eigen::VectorXd* per_joint = nullptr,
                      double cap = 0.3, double stop_below = -1e9);
  // Names the pairs in collision (distance < 0) at q, or closer than threshold.
  std::vector<std::string> Contacts(const Eigen::VectorXd& q, double threshold = 0.0);

 private:
  // The initial guess (see guess_bend); per_pair and per_joint receive the complete path
  // check of the returned guess (for row selection).
  Eigen::MatrixXd InitialGuess(const Eigen::VectorXd& start, const Eigen::VectorXd& goal, int T,
                               Eigen::VectorXd* per_pair, Eigen::VectorXd* per_joint);
  // What Plan plans: the cost and the endpoints.
  struct Problem {
    const WeightedSumCost* cost;
    const Eigen::VectorXd* start;
    const Eigen::VectorXd* goal;
    int T;
    double duration;  // s
    const std::string* what;
  };
  // One rung of Plan's fallback ladder: where the attempt starts and how Ipopt runs.
  struct Attempt {
    enum class Phase { kFirst, kRestart, kContinuation, kLongSolve } phase = Phase::kFirst;
    // kGiven: the caller's guess (or the planner's own); kPerturbed: the straight line (or the
    // caller's guess) bent by a random offset; kChained: the last continuation stage that
    // planned (else the given guess).
    enum class Guess { kGiven, kPerturbed, kChained } guess = Guess::kGiven;
    double mu = 0;             // Ipopt's initial barrier parameter
    double damping = 0;        // times SSD's Hessian, added to the Lagrangian's
    bool full_budget = false;  // max_iterations, not min(max_iterations, ipw * T)
    double style_scale = 1;    // continuation: weight of the terms beside the base term
    bool last_stage = false;   // continuation: the stage whose plan replaces the result
  };
  // The ladder for a problem from the options: the first attempt, the restarts, the
  // continuation's stages (when the cost has a base term beside others), the long solve.
  std::vector<Attempt> Ladder(const Problem& p) const;
  // One attempt from one initial guess (null: the planner's own).
  SolveResult PlanOnce(const Problem& p, const Attempt& a, const Eigen::MatrixXd* guess,
                       Trajectory* out);
  // Why start, goal, T or duration cannot be planned ("" when they can).
  std::string CheckEndpoints(const Eigen::VectorXd& start, const Eigen::VectorXd& goal, int T,
                             double duration, const std::string& what);
  // Rows for the pairs and joints near the path x (D x T); the guess's own path check when
  // given (null: checked here).
  RowSelection SelectRows(const Eigen::MatrixXd& x, const Eigen::VectorXd* guess_pp,
                          const Eigen::VectorXd* guess_pj);
  // Ipopt on nlp with this planner's options; returns Ipopt's ApplicationReturnStatus.
  int RunIpopt(TrajectoryNlp* nlp, int T, double mu, std::string* error, bool full_budget);
  const CollisionWorld& world_;
  PlannerOptions options_;
  CollisionChecker checker_;
  std::vector<char> never_close_;  // per pair: proved never within the margin (no rows)
  struct IpoptState;  // one IpoptApplication for every solve (option registration is not free)
  std::unique_ptr<IpoptState> ipopt_;
};

}  // namespace stylecost
