#include "learn/people/rater_factory.h"

#include "core/error.h"
#include "learn/people/human_rater.h"
#include "learn/people/label_server.h"

namespace stylecost {

std::unique_ptr<Rater> MakeRater(const RaterConfig& c, const RaterSetup& s,
                                 const std::string& field) {
  switch (c.kind) {
    case RaterKind::kSimulated:
      return std::make_unique<SimulatedRater>(s.style, s.traits, c.beta, c.lapse, s.seed,
                                              c.tie_band);
    case RaterKind::kExternal:
      if (c.command.empty())
        throw InputError(field + ".command: an external rater needs a command");
      return std::make_unique<ExternalRater>(c.command, c.timeout_s, c.protocol);
    case RaterKind::kHuman: {
      if (s.run_dir.empty() || s.job.empty())
        throw InputError(field +
                         ": a person labels on the labeling page of an experiment run "
                         "(stylecost run or stylecost label)");
      HumanRaterOptions ho;
      ho.run_dir = s.run_dir;
      ho.db = PeopleDbPath(s.run_dir);
      ho.job = s.job;
      ho.undo_window_s = s.undo_window_s;
      ho.timeout_s = c.timeout_s;
      ho.progress = s.progress;
      return std::make_unique<HumanRater>(ho);
    }
  }
  throw std::logic_error("MakeRater: unknown rater kind");
}

}  // namespace stylecost
