#include "learn/runner/simulated_study.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <random>
#include <set>

#include "core/error.h"

namespace stylecost {
namespace {

// Independent, order-free streams: one per (seed, study, participant).
std::mt19937_64 Stream(uint64_t seed, uint64_t study, uint64_t participant) {
  std::seed_seq s{static_cast<uint32_t>(seed), static_cast<uint32_t>(seed >> 32),
                  static_cast<uint32_t>(study), static_cast<uint32_t>(participant)};
  return std::mt19937_64(s);
}

double Logistic(std::mt19937_64* rng) {
  std::uniform_real_distribution<double> u(1e-12, 1 - 1e-12);
  const double p = u(*rng);
  return std::log(p / (1 - p));
}

double Gumbel(std::mt19937_64* rng) {
  std::uniform_real_distribution<double> u(1e-12, 1 - 1e-12);
  return -std::log(-std::log(u(*rng)));
}

}  // namespace

std::vector<Participant> MakeParticipants(int n, const ParticipantConfig& c, uint64_t seed) {
  std::vector<Participant> out;
  for (int i = 0; i < n; ++i) {
    std::mt19937_64 rng = Stream(seed, 0, i);
    std::uniform_real_distribution<double> u(0, 1);
    std::normal_distribution<double> g(0, 1);
    Participant p;
    p.id = i + 1;
    p.beta =
        std::exp(std::log(c.beta_min) + u(rng) * (std::log(c.beta_max) - std::log(c.beta_min)));
    p.lapse = c.lapse;
    p.bias = c.bias_sd * g(rng);
    std::mt19937_64 crowd = Stream(seed, 3, i);  // its own stream: the others stay as they were
    p.careless = c.random_fraction > 0 && u(crowd) < c.random_fraction;
    if (p.careless) p.lapse = 1;
    p.misses_checks = !p.careless && c.check_fail_fraction > 0 && u(crowd) < c.check_fail_fraction;
    out.push_back(p);
  }
  return out;
}

namespace {

// The stimuli of a run with their standardized intensities z_k = -(score_k - mean_k) / sd_k.
class Stimuli {
 public:
  Stimuli(const std::vector<Stimulus>& all, size_t styles, StudyResult* r) : all_(all) {
    for (const Stimulus& s : all)
      if (s.score.size() != styles)
        throw std::logic_error("RunStudies: a stimulus lacks style scores");
    r->mean.assign(styles, 0);
    r->sd.assign(styles, 1);
    for (size_t k = 0; k < styles; ++k) {
      double m = 0, v = 0;
      for (const Stimulus& s : all) m += s.score[k];
      m /= std::max<size_t>(1, all.size());
      for (const Stimulus& s : all) v += (s.score[k] - m) * (s.score[k] - m);
      v = all.size() > 1 ? std::sqrt(v / (all.size() - 1)) : 0;
      r->mean[k] = m;
      r->sd[k] = v > 1e-12 ? v : 1;
    }
    mean_ = r->mean;
    sd_ = r->sd;
    for (const Stimulus& s : all) {  // instances in order of first appearance
      auto& v = instances_[s.task];
      if (std::find(v.begin(), v.end(), s.instance) == v.end()) v.push_back(s.instance);
    }
  }
  double Z(const Stimulus& s, size_t k) const { return -(s.score[k] - mean_[k]) / sd_[k]; }
  const std::vector<std::string>& Instances(const std::string& task) { return instances_[task]; }
  // Throws std::logic_error when the run lacks the motion.
  const Stimulus* Find(const std::string& task, const std::string& inst, const std::string& style,
                       const std::string& cost) const {
    for (const Stimulus& s : all_)
      if (s.task == task && s.instance == inst && s.style == style && s.cost == cost) return &s;
    throw std::logic_error("RunStudies: no motion for " + task + "/" + inst + " " + style + " " +
                           cost);
  }

 private:
  const std::vector<Stimulus>& all_;
  std::vector<double> mean_, sd_;
  std::map<std::string, std::vector<std::string>> instances_;
};

int Rating(const Participant& p, double z, std::mt19937_64* rng) {
  std::uniform_real_distribution<double> u(0, 1);
  if (u(*rng) < p.lapse) return 1 + static_cast<int>(u(*rng) * 7) % 7;
  const double latent = 4 + 1.5 * (z + Logistic(rng) / p.beta) + p.bias;
  return std::clamp(static_cast<int>(std::lround(latent)), 1, 7);
}

// Forced choice of the most [style k] of a group: Boltzmann, or uniform on a lapse.
size_t Choose(const Participant& p, const Stimuli& st, const std::vector<const Stimulus*>& group,
              size_t k, std::mt19937_64* rng) {
  std::uniform_real_distribution<double> u(0, 1);
  if (u(*rng) < p.lapse) return static_cast<size_t>(u(*rng) * group.size()) % group.size();
  std::vector<double> w(group.size());
  double mx = -INFINITY;
  for (size_t j = 0; j < group.size(); ++j) mx = std::max(mx, p.beta * st.Z(*group[j], k));
  double tot = 0;
  for (size_t j = 0; j < group.size(); ++j)
    tot += w[j] = std::exp(p.beta * st.Z(*group[j], k) - mx);
  double x = u(*rng) * tot;
  for (size_t j = 0; j < group.size(); ++j) {
    if (x < w[j]) return j;
    x -= w[j];
  }
  return group.size() - 1;
}

// Study 1: participant p sees task p mod #tasks; per instance and style group {learned costs,
// SSD}, rates every motion on every style and picks the most [style] one.
void Study1(const std::vector<std::string>& styles, const std::vector<std::string>& learned,
            const std::vector<std::string>& tasks, Stimuli* st, const Participant& p, uint64_t seed,
            StudyResult* r) {
  std::mt19937_64 rng = Stream(seed, 1, p.id);
  const std::string& task = tasks[(p.id - 1) % tasks.size()];
  for (const std::string& inst : st->Instances(task)) {
    for (size_t gs = 0; gs < styles.size(); ++gs) {
      std::vector<const Stimulus*> group;
      for (const std::string& c : learned) group.push_back(st->Find(task, inst, styles[gs], c));
      group.push_back(st->Find(task, inst, "", "ssd"));
      for (const Stimulus* s : group)
        for (size_t k = 0; k < styles.size(); ++k)
          r->ratings.push_back({p.id, task, inst, styles[gs], s->cost, s->style, styles[k],
                                Rating(p, st->Z(*s, k), &rng)});
      r->choices.push_back(
          {p.id, task, inst, styles[gs], group[Choose(p, *st, group, gs, &rng)]->cost});
    }
  }
}

// Study 2: per task instance and learned cost, the motions of every style plus SSD, ranked for
// each style (Plackett-Luce by Gumbel-max; a lapse ranks at random).
void Study2(const std::vector<std::string>& styles, const std::vector<std::string>& learned,
            const std::vector<std::string>& tasks, Stimuli* st, const Participant& p, uint64_t seed,
            StudyResult* r) {
  std::mt19937_64 rng = Stream(seed, 2, p.id);
  std::uniform_real_distribution<double> u(0, 1);
  for (const std::string& task : tasks)
    for (const std::string& inst : st->Instances(task))
      for (const std::string& c : learned) {
        std::vector<const Stimulus*> set;
        for (const std::string& s : styles) set.push_back(st->Find(task, inst, s, c));
        set.push_back(st->Find(task, inst, "", "ssd"));
        for (size_t k = 0; k < styles.size(); ++k) {
          std::vector<double> key(set.size());
          const bool lapse = u(rng) < p.lapse;
          for (size_t j = 0; j < set.size(); ++j)
            key[j] = (lapse ? 0 : p.beta * st->Z(*set[j], k)) + Gumbel(&rng);
          std::vector<size_t> order(set.size());
          std::iota(order.begin(), order.end(), 0);
          std::sort(order.begin(), order.end(),
                    [&](size_t a, size_t b) { return key[a] > key[b]; });
          for (size_t pos = 0; pos < order.size(); ++pos) {
            const Stimulus* s = set[order[pos]];
            r->ranks.push_back({p.id, task, inst, c, styles[k], s->cost, s->style,
                                static_cast<int>(pos) + 1, static_cast<int>(set.size() - pos)});
          }
        }
      }
}

}  // namespace

StudyResult RunStudies(const std::vector<std::string>& styles,
                       const std::vector<std::string>& learned_costs,
                       const std::vector<std::string>& tasks, const std::vector<Stimulus>& stimuli,
                       int n1, int n2, const ParticipantConfig& pc, uint64_t seed, int catch_trials,
                       int exclude_after_failed) {
  StudyResult r;
  Stimuli st(stimuli, styles.size(), &r);
  // The catch trials: two options each (same or not; robot 1 or 2), a lapse answers at random.
  auto checks = [&](Participant* p, uint64_t study) {
    std::mt19937_64 rng = Stream(seed, 3 + study, p->id);
    std::uniform_real_distribution<double> u(0, 1);
    const double fail = 0.5 * (p->misses_checks ? 1.0 : p->lapse);
    for (int t = 0; t < catch_trials; ++t) p->checks_failed += u(rng) < fail;
    p->excluded = catch_trials > 0 && p->checks_failed >= exclude_after_failed;
  };
  r.study1_participants = MakeParticipants(n1, pc, seed ^ 0x51);
  for (Participant& p : r.study1_participants) {
    Study1(styles, learned_costs, tasks, &st, p, seed, &r);
    checks(&p, 1);
  }
  r.study2_participants = MakeParticipants(n2, pc, seed ^ 0x52);
  for (Participant& p : r.study2_participants) {
    Study2(styles, learned_costs, tasks, &st, p, seed, &r);
    checks(&p, 2);
  }
  return r;
}

StudyResult Included(const StudyResult& r) {
  StudyResult o = r;
  std::set<int> out1, out2;
  for (const Participant& p : r.study1_participants)
    if (p.excluded) out1.insert(p.id);
  for (const Participant& p : r.study2_participants)
    if (p.excluded) out2.insert(p.id);
  o.ratings.clear();
  o.choices.clear();
  o.ranks.clear();
  for (const auto& x : r.ratings)
    if (!out1.count(x.participant)) o.ratings.push_back(x);
  for (const auto& x : r.choices)
    if (!out1.count(x.participant)) o.choices.push_back(x);
  for (const auto& x : r.ranks)
    if (!out2.count(x.participant)) o.ranks.push_back(x);
  return o;
}

}  // namespace stylecost
