// Raters answer pairwise queries ("Which robot looks more sad?") about executed motions.
//
// Simulated raters score the MuJoCo-tracked motion at the control rate by what a person would
// see, with properties the featurized cost does not use directly (lower score = more of the
// style; see StyleScore), and choose with Boltzmann rationality plus a lapse rate:
//   P(A) = (1 - lapse) sigma(beta (s_B - s_A)) + lapse / 2.
// The external rater is any program speaking the line-based JSON protocol in the README.
#pragma once

#include <sys/types.h>

#include <Eigen/Dense>
#include <chrono>
#include <cstdio>
#include <functional>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "core/config_rule.h"
#include "learn/preferences.h"
#include "sim/executor.h"

namespace stylecost {

struct RaterQuery {
  int id = 0;
  std::string style;  // "sad"
  const TrackedMotion* a = nullptr;
  const TrackedMotion* b = nullptr;
  std::string video_a, video_b;  // empty when not rendered
  std::string task, instance;
  int batch = 0;
  const MujocoModel* model = nullptr;            // the scene the motions ran in (for rendering)
  const Eigen::MatrixXd* waypoints_a = nullptr;  // D x T, rad
  const Eigen::MatrixXd* waypoints_b = nullptr;
};

// The question put to people: "Which robot looks more sad?"
std::string StyleQuestion(const std::string& style);

class Rater {
 public:
  virtual ~Rater() = default;
  // Throws RaterError when the rater cannot answer (crash, timeout, malformed answer).
  virtual Choice Answer(const RaterQuery& q) = 0;
  // A batch of queries, answered in any order: on_answer(index, choice) is called once per
  // query as its answer becomes final. The default asks them one by one with Answer().
  virtual void AnswerBatch(const std::vector<RaterQuery>& qs,
                           const std::function<void(size_t, Choice)>& on_answer) {
    for (size_t i = 0; i < qs.size(); ++i) on_answer(i, Answer(qs[i]));
  }
  virtual std::string Describe() const = 0;
  // Called once when the learning job asks no more (the labeling page is told so).
  virtual void Finish() {}
};

class RaterError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// What a simulated rater sees in a motion (from the tracked end-effector states at the control
// rate, over the trajectory's duration).
struct MotionTraits {
  double lift = 0;            // mean height above the straight start-goal line at the same time, m
  double pointing_up = 0;     // mean z component of the pointing direction (-1 down .. 1 up)
  double peak_speed = 0;      // end-effector, m/s
  double pause_fraction = 0;  // middle 80% of the time spent below 15% of the peak speed
  int speed_peaks = 0;        // surges: above 30% of the peak, separated by dips to half
  double jerk = 0;            // RMS end-effector jerk, m/s^3
};
MotionTraits Traits(const TrackedMotion& m);

// How much of a style a simulated rater sees: intensity = sum of weight x trait; the score is
// -intensity (lower = more of the style). A user-defined style gives its own weights.
struct TraitWeights {
  double lift = 0;            // per m
  double pointing_up = 0;     // per unit of z
  double peak_speed = 0;      // per m/s
  double pause_fraction = 0;  // per unit fraction
  double speed_peaks = 0;     // per peak
  double jerk = 0;            // per m/s^3
  double Intensity(const MotionTraits& t) const;
  static const std::vector<std::string>& Names();  // "lift", ... in the order above
  double& operator[](size_t i);                    // by Names() index
  double operator[](size_t i) const;
};

// The paper's styles; throws InputError for another style:
//   happy:    lift / 5 cm + pointing_up / 0.5 + peak_speed / 0.8 m/s
//   sad:      -(lift / 5 cm + pointing_up / 0.5 + peak_speed / 0.8 m/s)
//   hesitant: pause_fraction / 0.15 + speed_peaks + jerk / 40 m/s^3
//   nervous:  speed_peaks + jerk / 20 m/s^3 (learn/styles.cc: a style no feature describes)
TraitWeights BuiltinTraitWeights(const std::string& style);
bool HasBuiltinRater(const std::string& style);

// Score (lower = more of the style) of the paper's styles; throws InputError for another style.
double StyleScore(const std::string& style, const MotionTraits& t);

class SimulatedRater final : public Rater {
 public:
  // Each answer draws from its own stream, seeded by (seed, query id): the answer to a query
  // does not depend on which queries were asked before (a resumed run answers as a fresh one).
  SimulatedRater(std::string style, double beta, double lapse, uint64_t seed, double tie_band = 0);
  SimulatedRater(std::string style, const TraitWeights& w, double beta, double lapse, uint64_t seed,
                 double tie_band = 0);
  Choice Answer(const RaterQuery& q) override;
  std::string Describe() const override;
  double ProbabilityA(const TrackedMotion& a, const TrackedMotion& b) const;

 private:
  double ProbabilityA(double score_a, double score_b) const;
  std::string style_;
  TraitWeights weights_;
  double beta_, lapse_, tie_band_;
  uint64_t seed_;
};

// Runs `command` through /bin/sh once and keeps it running; writes one query per line to its
// stdin, reads one answer per line from its stdout within timeout_s.
// Protocol 2 (the default): every query carries "protocol": 2 and its "id"; an answer must echo
// the id ({"id": 3, "choice": "A"}), else the answer is refused (RaterError naming the query):
// an extra or missing line can no longer shift answers onto other queries. Protocol 1 (answers
// without ids, taken in order) only when asked for explicitly. The program runs in its own
// process group, which is killed when the rater stops (timeout, bad answer, end of training).
class ExternalRater final : public Rater {
 public:
  ExternalRater(std::string command, double timeout_s = 30, int protocol = 2);
  ~ExternalRater() override;
  Choice Answer(const RaterQuery& q) override;
  std::string Describe() const override { return "external: " + command_; }
  // The query line (one JSON object) sent for q.
  static std::string QueryLine(const RaterQuery& q, int protocol = 2);

 private:
  void Start();
  void Stop();
  using Deadline = std::chrono::steady_clock::time_point;
  // Writes the query line before the deadline; RaterError (the rater stopped) otherwise.
  void Send(const std::string& line, Deadline deadline, const std::string& ctx);
  // The next answer line before the deadline; RaterError (the rater stopped) otherwise.
  std::string ReadLine(Deadline deadline, const std::string& ctx);
  std::string command_;
  double timeout_s_;
  int protocol_;
  pid_t pid_ = -1;
  int to_child_ = -1, from_child_ = -1;
  std::string buffer_;
};

// Who answers a style's queries, as an experiment file or `stylecost train` describes it. The
// one factory that builds a Rater from it is learn/people/rater_factory.h (it knows people too).
enum class RaterKind { kSimulated, kExternal, kHuman };
const char* ToString(RaterKind k);  // "simulated", "external", "human"
std::optional<RaterKind> RaterKindFromString(const std::string& s);
inline std::vector<RaterKind> EnumValues(RaterKind) {
  return {RaterKind::kSimulated, RaterKind::kExternal, RaterKind::kHuman};
}

struct RaterConfig {
  RaterKind kind = RaterKind::kSimulated;
  double beta = 5;        // simulated: rationality, per unit of score
  double lapse = 0.05;    // simulated: probability of a random answer
  double tie_band = 0;    // simulated: |score difference| below this is a tie
  std::string command;    // external: run through /bin/sh
  double timeout_s = 30;  // external: per answer; human: per batch (0: none)
  int protocol = 2;       // external: 2 (answers echo the query id) or 1 (no ids, in order)
  template <class V>
  void Visit(V& v) {
    v("kind", kind);
    v("beta", beta, Rule::NonNegative());
    v("lapse", lapse, Rule::Probability());
    v("tie_band", tie_band, Rule::NonNegative());
    v("command", command);
    v("timeout_s", timeout_s, Rule::NonNegative());
    v("protocol", protocol, Rule::Range(1, 2));
  }
};

}  // namespace stylecost
