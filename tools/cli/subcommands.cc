#include <iostream>

#include "core/error.h"
#include "learn/raters.h"
#include "tools/cli/cli_flags.h"
#include "tools/cli/subcommand.h"

namespace stylecost {

const std::vector<AddSubcommand>& Subcommands() {
  static const std::vector<AddSubcommand> table{
      AddPlan,       AddDemo,         AddGenerate,       AddBenchPlan, AddCheckModel,
      AddSimulate,   AddRender,       AddBenchSim,       AddTrain,     AddPretrain,
      AddRun,        AddSweep,        AddSweepReport,    AddLabel,     AddStudy,
      AddBenchLearn, AddBenchQueries, AddBenchDistances, AddStudio};
  return table;
}

int RunChosen(const std::vector<Subcommand>& subs) {
  try {
    for (const Subcommand& s : subs)
      if (*s.app) return s.run();
  } catch (const RaterError& e) {
    std::cerr << "error: " << e.what() << " (the labels given so far are in the label log)\n";
    return 4;
  } catch (const InputError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "internal error: " << e.what() << "\n";
    return 3;
  }
  return 0;
}

void AddPlannerOptions(CLI::App* c, PlannerOptions* p) {
  c->add_option("--margin", p->path.margin, "Required clearance to obstacles and links (m)")
      ->check(RuleCheck(Rule::NonNegative()));
  c->add_option("--samples", p->path.samples_per_segment, "Collision samples per segment")
      ->check(RuleCheck(Rule::Positive()));
  c->add_option("--max-iterations", p->max_iterations, "Ipopt iteration limit")
      ->check(RuleCheck(Rule::Positive()));
  c->add_option("--mu-init", p->mu_init, "Ipopt's initial barrier parameter")
      ->check(RuleCheck(Rule::Positive()));
  c->add_option("--stall-iterations", p->stall_iterations,
                "Stop a solve at a feasible iterate once the objective has stayed within "
                "the planner's stall_tolerance (1e-3 relative) for this many iterations (0: never)")
      ->check(CLI::NonNegativeNumber);
  c->add_option("--stall-tolerance", p->stall_tolerance,
                "The stall stop's relative spread of the objectives (default 1e-3)")
      ->check(RuleCheck(Rule::Positive()));
  c->add_option("--max-violation-factor", p->max_violation_factor,
                "Ipopt theta_max_fact: the largest constraint violation (1-norm) a trial point "
                "may have, times max(1, the initial one); Ipopt's default is 1e4")
      ->check(RuleCheck(Rule::Positive()));
  c->add_option("--ipopt-print-level", p->print_level, "Ipopt print level (0-12)")
      ->check(CLI::Range(0, 12));
  c->add_flag("!--fcl-distances", p->closed_form_distances,
              "Measure every pair with FCL's GJK instead of the closed forms (capsules and "
              "spheres against spheres, capsules, boxes and cylinders), for comparisons");
  c->add_flag("--pair-proof", p->prove_safe_pairs,
              "No rows for self pairs that a proof over the joint limits shows never come "
              "within the margin (core/collision/safe_pairs.h; off by default)");
  c->add_option("--linear-solver", p->linear_solver,
                "KKT solver: condensed (banded Cholesky) or mumps")
      ->check(CLI::IsMember({"condensed", "mumps"}));
}

void AddServerOptions(CLI::App* c, ServerOptions* o) {
  c->add_option("--bind", o->bind, "Address to listen on (non-loopback needs the token)");
  c->add_option("--port", o->port, "Port (0: any free port)")->check(CLI::Range(0, 65535));
  c->add_option("--token", o->token,
                "Access token (default: a new random one, also on loopback; the printed URL "
                "carries it)");
  c->add_option("--lease", o->lease_s,
                "Seconds a query shown to a labeler is held for them against other labelers "
                "(an answer after that still counts while nobody else took the query)")
      ->check(CLI::Range(1.0, 86400.0));
  c->add_flag("--log-requests", o->log_requests, "Print each request");
  c->add_option("--public-url", o->public_url,
                "Behind a reverse proxy (tools/deploy/): the participants' https://HOST[:PORT]; "
                "participant pages then need no token, and each client is rate limited");
}

}  // namespace stylecost
