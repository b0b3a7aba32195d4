#include "learn/runner/simulated_study.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <random>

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
    out.push_back(p);
  }
  return out;
}

StudyResult RunStudies(const std::vector<std::string>& styles,
                       const std::vector<std::string>& learned_costs,
                       const std::vector<std::string>& tasks, const std::vector<Stimulus>& stimuli,
                       int n1, int n2, const ParticipantConfig& pc, uint64_t seed) {
  StudyResult r;
  const size_t S = styles.size();
  for (const Stimulus& s : stimuli)
    if (s.score.size() != S) throw std::logic_error("RunStudies: a stimulus lacks style scores");
  // Standardization over all stimuli.
  r.mean.assign(S, 0);
  r.sd.assign(S, 1);
  for (size_t k = 0; k < S; ++k) {
    double m = 0, v = 0;
    for (const Stimulus& s : stimuli) m += s.score[k];
    m /= std::max<size_t>(1, stimuli.size());
    for (const Stimulus& s : stimuli) v += (s.score[k] - m) * (s.score[k] - m);
    v = stimuli.size() > 1 ? std::sqrt(v / (stimuli.size() - 1)) : 0;
    r.mean[k] = m;
    r.sd[k] = v > 1e-12 ? v : 1;
  }
  auto z = [&](const Stimulus& s, size_t k) { return -(s.score[k] - r.mean[k]) / r.sd[k]; };
  // Stimuli by (task, instance): the instances in order of first appearance.
  std::map<std::string, std::vector<std::string>> instances;
  for (const Stimulus& s : stimuli) {
    auto& v = instances[s.task];
    if (std::find(v.begin(), v.end(), s.instance) == v.end()) v.push_back(s.instance);
  }
  auto find = [&](const std::string& task, const std::string& inst, const std::string& style,
                  const std::string& cost) -> const Stimulus* {
    for (const Stimulus& s : stimuli)
      if (s.task == task && s.instance == inst && s.style == style && s.cost == cost) return &s;
    return nullptr;
  };

  // Study 1.
  r.study1_participants = MakeParticipants(n1, pc, seed ^ 0x51);
  for (const Participant& p : r.study1_participants) {
    std::mt19937_64 rng = Stream(seed, 1, p.id);
    std::uniform_real_distribution<double> u(0, 1);
    const std::string& task = tasks[(p.id - 1) % tasks.size()];
    for (const std::string& inst : instances[task]) {
      for (size_t gs = 0; gs < S; ++gs) {
        std::vector<const Stimulus*> group;
        for (const std::string& c : learned_costs) group.push_back(find(task, inst, styles[gs], c));
        group.push_back(find(task, inst, "", "ssd"));
        for (const Stimulus* s : group) {
          if (!s) throw std::logic_error("RunStudies: a Study 1 group lacks a motion");
          for (size_t k = 0; k < S; ++k) {
            int rating;
            if (u(rng) < p.lapse) {
              rating = 1 + static_cast<int>(u(rng) * 7) % 7;
            } else {
              const double latent = 4 + 1.5 * (z(*s, k) + Logistic(&rng) / p.beta) + p.bias;
              rating = std::clamp(static_cast<int>(std::lround(latent)), 1, 7);
            }
            r.ratings.push_back(
                {p.id, task, inst, styles[gs], s->cost, s->style, styles[k], rating});
          }
        }
        // Forced choice: the most [style] of the group.
        size_t pick;
        if (u(rng) < p.lapse) {
          pick = static_cast<size_t>(u(rng) * group.size()) % group.size();
        } else {
          std::vector<double> w(group.size());
          double mx = -INFINITY;
          for (size_t j = 0; j < group.size(); ++j) mx = std::max(mx, p.beta * z(*group[j], gs));
          double tot = 0;
          for (size_t j = 0; j < group.size(); ++j)
            tot += w[j] = std::exp(p.beta * z(*group[j], gs) - mx);
          double x = u(rng) * tot;
          pick = group.size() - 1;
          for (size_t j = 0; j < group.size(); ++j) {
            if (x < w[j]) {
              pick = j;
              break;
            }
            x -= w[j];
          }
        }
        r.choices.push_back({p.id, task, inst, styles[gs], group[pick]->cost});
      }
    }
  }

  // Study 2.
  r.study2_participants = MakeParticipants(n2, pc, seed ^ 0x52);
  for (const Participant& p : r.study2_participants) {
    std::mt19937_64 rng = Stream(seed, 2, p.id);
    std::uniform_real_distribution<double> u(0, 1);
    for (const std::string& task : tasks) {
      for (const std::string& inst : instances[task]) {
        for (const std::string& c : learned_costs) {
          std::vector<const Stimulus*> set;
          for (const std::string& st : styles) set.push_back(find(task, inst, st, c));
          set.push_back(find(task, inst, "", "ssd"));
          for (size_t k = 0; k < S; ++k) {
            std::vector<double> key(set.size());
            const bool lapse = u(rng) < p.lapse;
            for (size_t j = 0; j < set.size(); ++j)
              key[j] = (lapse ? 0 : p.beta * z(*set[j], k)) + Gumbel(&rng);
            std::vector<size_t> order(set.size());
            std::iota(order.begin(), order.end(), 0);
            std::sort(order.begin(), order.end(),
                      [&](size_t a, size_t b) { return key[a] > key[b]; });
            for (size_t pos = 0; pos < order.size(); ++pos) {
              const Stimulus* s = set[order[pos]];
              r.ranks.push_back({p.id, task, inst, c, styles[k], s->cost, s->style,
                                 static_cast<int>(pos) + 1, static_cast<int>(set.size() - pos)});
            }
          }
        }
      }
    }
  }
  return r;
}

}  // namespace stylecost
