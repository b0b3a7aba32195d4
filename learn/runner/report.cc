#include "learn/runner/report.h"

#include <algorithm>
#include <cstdio>

#include "learn/runner/anova.h"
#include "learn/runner/study_stats.h"

namespace stylecost {
namespace {

using nlohmann::json;

std::string Num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::vector<std::string> StyleNames(const ExperimentConfig& c) {
  std::vector<std::string> s;
  for (const auto& st : c.styles) s.push_back(st.name);
  return s;
}

// metrics["learning"] and learning_curve.csv.
json LearningMetrics(const ExperimentConfig& c, const RunResults& r, std::string* csv) {
  const std::vector<std::string> styles = StyleNames(c);
  json out = json::array();
  *csv = "style,cost,labels,heldout_accuracy,training_accuracy\n";
  for (const auto& [key, res] : r.learned->results) {
    json entry = {{"style", res["style"]}, {"cost", res["cost"]}, {"labels", res["labels"]}};
    json curve = json::array();
    for (const auto& b : res["batches"]) {
      curve.push_back({{"labels", b["labels"]},
                       {"heldout_accuracy", b["heldout_accuracy"]},
                       {"training_accuracy", b["training_accuracy"]}});
      *csv += res["style"].get<std::string>() + "," + res["cost"].get<std::string>() + "," +
              std::to_string(b["labels"].get<int>()) + "," +
              (b["heldout_accuracy"].is_null() ? "" : Num(b["heldout_accuracy"].get<double>())) +
              "," + Num(b["training_accuracy"].get<double>()) + "\n";
    }
    entry["heldout_accuracy"] = curve.empty() ? json(nullptr) : curve.back()["heldout_accuracy"];
    const size_t st =
        std::find(styles.begin(), styles.end(), res["style"].get<std::string>()) - styles.begin();
    entry["heldout_pairs"] = r.pool->pairs[st].size();
    entry["curve"] = curve;
    out.push_back(entry);
  }
  return out;
}

// The named weights of each style's cost of one kind (metrics["KIND_weights"]), and their
// posterior spread (metrics["KIND_posterior_sd"]).
json KindWeights(const RunResults& r, const std::string& kind, bool spread) {
  json w = json::object();
  for (const auto& [key, sc] : r.learned->costs) {
    if (sc.kind_name() != kind) continue;
    const auto nw = sc.model->Weights();
    if (!nw) continue;
    const Eigen::VectorXd sd = sc.model->WeightSpread();
    if (spread && sd.size() == 0) continue;
    for (size_t i = 0; i < nw->labels.size(); ++i) {
      if (!spread)
        w[sc.style][nw->labels[i]] = nw->values[i];
      else if (static_cast<int>(i) < sd.size())
        w[sc.style][nw->labels[i]] = sd[i];
    }
  }
  return w;
}

// The learned kinds whose costs have named weights.
std::vector<std::string> WeightedKinds(const ExperimentConfig& c, const RunResults& r) {
  std::vector<std::string> out;
  for (const std::string& kind : c.LearnedCosts())
    for (const StyleConfig& s : c.styles) {
      auto it = r.learned->costs.find(s.name + "_" + kind);
      if (it != r.learned->costs.end() && it->second.model->Weights()) {
        out.push_back(kind);
        break;
      }
    }
  return out;
}

std::vector<double> TraitValues(const MotionTraits& t) {
  return {t.lift, t.pointing_up, t.peak_speed, t.pause_fraction, static_cast<double>(t.speed_peaks),
          t.jerk};
}

// metrics["motions"] and motions.csv.
json MotionMetrics(const ExperimentConfig& c, const RunResults& r, std::string* pc) {
  const std::vector<std::string> styles = StyleNames(c);
  *pc =
      "task,instance,style,cost,status,planned_ok,iterations,min_clearance_m,"
      "tracking_ok,max_joint_error_rad";
  for (const auto& n : TraitWeights::Names()) *pc += "," + n;
  for (const auto& s : styles) *pc += ",score_" + s;
  *pc += "\n";
  json out = json::array();
  const auto& motions = r.evaluation->motions;
  for (size_t i = 0; i < motions.size(); ++i) {
    const Motion& m = motions[i];
    const std::vector<double> tv = TraitValues(m.traits);
    json traits = json::object(), scores = json::object();
    for (size_t k = 0; k < TraitWeights::Names().size(); ++k)
      traits[TraitWeights::Names()[k]] = tv[k];
    for (size_t k = 0; k < styles.size(); ++k)  // no simulated rater's score without traits
      scores[styles[k]] = c.styles[k].has_traits ? json((*r.stimuli)[i].score[k]) : json();
    out.push_back({{"task", m.task},
                   {"instance", m.instance},
                   {"style", m.style.empty() ? json(nullptr) : json(m.style)},
                   {"cost", m.cost},
                   {"status", ToString(m.result.status)},
                   {"planned_ok", m.planned_ok},
                   {"iterations", m.result.iterations},
                   {"min_clearance_m", m.result.check.min_clearance},
                   {"tracking_ok", m.tracked.report.ok()},
                   {"max_joint_error_rad", m.tracked.report.max_joint_error},
                   {"traits", traits},
                   {"scores", scores},
                   {"trajectory", m.traj_file},
                   {"tracked", m.tracked_file},
                   {"video", m.video_file}});
    *pc += m.task + "," + m.instance + "," + m.style + "," + m.cost + "," +
           ToString(m.result.status) + "," + (m.planned_ok ? "1" : "0") + "," +
           std::to_string(m.result.iterations) + "," + Num(m.result.check.min_clearance) + "," +
           (m.tracked.report.ok() ? "1" : "0") + "," + Num(m.tracked.report.max_joint_error);
    for (double v : tv) *pc += "," + Num(v);
    for (const auto& s : styles)
      *pc += "," + (scores[s].is_null() ? std::string() : Num(scores[s].get<double>()));
    *pc += "\n";
  }
  return out;
}

void WriteStudyRows(const StudyResult& s, RunDir* run) {
  std::map<int, double> beta;
  for (const auto& p : s.study1_participants) beta[p.id] = p.beta;
  std::string r1 =
      "participant,beta,task,instance,group_style,cost,motion_style,rated_style,rating\n";
  for (const RatingRow& r : s.ratings)
    r1 += std::to_string(r.participant) + "," + Num(beta[r.participant]) + "," + r.task + "," +
          r.instance + "," + r.group_style + "," + r.cost + "," + r.motion_style + "," +
          r.rated_style + "," + std::to_string(r.rating) + "\n";
  run->Write("study1_ratings.csv", r1);
  std::string c1 = "participant,task,instance,style,chosen_cost\n";
  for (const ChoiceRow& r : s.choices)
    c1 += std::to_string(r.participant) + "," + r.task + "," + r.instance + "," + r.style + "," +
          r.chosen_cost + "\n";
  run->Write("study1_choices.csv", c1);
  std::string r2 =
      "participant,task,instance,set_cost,ranked_style,motion_cost,motion_style,position,score\n";
  for (const RankRow& r : s.ranks)
    r2 += std::to_string(r.participant) + "," + r.task + "," + r.instance + "," + r.set_cost + "," +
          r.ranked_style + "," + r.motion_cost + "," + r.motion_style + "," +
          std::to_string(r.position) + "," + std::to_string(r.score) + "\n";
  run->Write("study2_ranks.csv", r2);
}

// What the catch trials' exclusions did (issue 28): who was careless and who was excluded, and
// the analysis with everyone beside the one of the included participants (`with`: stats.json's
// tests and anova_study1, computed on them already).
json CrowdEffect(const ExperimentConfig& c, const StudyResult& s,
                 const std::vector<std::string>& styles, const json& with) {
  json out = {
      {"random_fraction", c.evaluation.participants.random_fraction},
      {"catch_trials", c.online.catch_trials.size()},
      {"exclusion_rule", "failed at least " + std::to_string(c.online.exclude_after_failed) +
                             " of the catch trials"}};
  for (int study : {1, 2}) {
    int n = 0, careless = 0, excluded = 0, caught = 0;
    for (const auto& p : study == 1 ? s.study1_participants : s.study2_participants) {
      ++n;
      careless += p.careless;
      excluded += p.excluded;
      caught += p.careless && p.excluded;
    }
    out["study" + std::to_string(study)] = {{"participants", n},
                                            {"careless", careless},
                                            {"excluded", excluded},
                                            {"excluded_careless", caught},
                                            {"excluded_attentive", excluded - caught}};
  }
  const StudyRows all{s.ratings, s.choices, s.ranks};
  json tests = json::array();
  const json without = StudyTests(all, styles, c.LearnedCosts());
  for (size_t i = 0; i < with["tests"].size() && i < without["tests"].size(); ++i) {
    const json& a = with["tests"][i];
    const json& b = without["tests"][i];
    tests.push_back({{"study", a["study"]},
                     {"measure", a["measure"]},
                     {"style", a["style"]},
                     {"cost", a["cost"]},
                     {"p_holm_included", a["p_holm"]},
                     {"p_holm_everyone", b["p_holm"]}});
  }
  out["tests"] = tests;
  auto cost_f = [&](const json& a) {
    if (!a.contains("effects")) return json();
    for (const auto& e : a["effects"])
      if (e["effect"] == "cost")
        return json{{"F", e["F"]}, {"df", e["df"]}, {"df_error", e["df_error"]}, {"p", e["p"]}};
    return json();
  };
  out["anova_cost"] = {{"included", cost_f(with["anova_study1"])},
                       {"everyone", cost_f(Study1Anova(all, styles, c.costs))}};
  return out;
}

json Participants(const StudyResult& s) {
  json part = json::array();
  for (int study : {1, 2})
    for (const auto& p : study == 1 ? s.study1_participants : s.study2_participants)
      part.push_back({{"study", study},
                      {"id", p.id},
                      {"beta", p.beta},
                      {"lapse", p.lapse},
                      {"bias", p.bias},
                      {"careless", p.careless},
                      {"misses_checks", p.misses_checks},
                      {"checks_failed", p.checks_failed},
                      {"excluded", p.excluded}});
  return part;
}

// weights.csv and weights.md: a row per style and kind with named weights (the style's name
// for the first such kind, STYLE/KIND for others), their BT scale and spread.
void WriteWeights(const ExperimentConfig& c, const RunResults& r, RunDir* run) {
  const std::vector<std::string> kinds = WeightedKinds(c, r);
  std::vector<std::pair<std::string, const StyleCost*>> rows;
  std::vector<std::string> cols;
  for (size_t k = 0; k < kinds.size(); ++k)
    for (const StyleConfig& s : c.styles) {
      auto it = r.learned->costs.find(s.name + "_" + kinds[k]);
      if (it == r.learned->costs.end() || !it->second.model->Weights()) continue;
      rows.push_back({k == 0 ? s.name : s.name + "/" + kinds[k], &it->second});
      const auto w = it->second.model->Weights();
      for (const auto& l : w->labels)
        if (std::find(cols.begin(), cols.end(), l) == cols.end()) cols.push_back(l);
    }
  if (cols.empty()) return;
  std::string csv = "style", md = "| style |";
  for (const auto& l : cols) {
    csv += "," + l;
    md += " " + l + " |";
  }
  csv += ",bt_scale\n";
  md += " bt_scale |\n|---|";
  for (size_t i = 0; i <= cols.size(); ++i) md += "---|";
  md += "\n";
  for (const auto& [name, sc] : rows) {
    const NamedWeights nw = *sc->model->Weights();
    const auto& labels = nw.labels;
    csv += name;
    md += "| w_" + name + " |";
    for (const auto& l : cols) {
      const auto p = std::find(labels.begin(), labels.end(), l);
      const std::string v = p == labels.end() ? "" : Num(nw.values[p - labels.begin()]);
      csv += "," + v;
      md += " " + v + " |";
    }
    const double bt = sc->training.value("bt_scale", 0.0);
    csv += "," + Num(bt) + "\n";
    md += " " + Num(bt) + " |\n";
    const Eigen::VectorXd sd = sc->model->WeightSpread();
    if (sd.size() > 0) {  // how sure the learner is, per weight
      md += "| posterior sd |";
      for (const auto& l : cols) {
        const auto p = std::find(labels.begin(), labels.end(), l);
        md += " " + (p == labels.end() ? std::string() : Num(sd[p - labels.begin()])) + " |";
      }
      md += " |\n";
    }
  }
  run->Write("weights.csv", csv);
  run->Write("weights.md", md);
}

// Series for the plots: end-effector position and speed at 50 Hz over the motion.
void WritePlotData(const RunScenes& scenes, const RunResults& r, RunDir* run) {
  json j = json::array();
  for (const Motion& m : r.evaluation->motions) {
    json t = json::array(), x = json::array(), y = json::array(), z = json::array(),
         v = json::array();
    const int n = m.tracked.num_steps();
    const int stride = std::max(1, static_cast<int>(std::lround(0.02 / m.tracked.report.dt)));
    for (int k = 0; k < n; k += stride) {
      if (m.tracked.time[k] > m.traj.duration + 1e-9) break;
      const EeState& e = m.tracked.ee[k];
      t.push_back(m.tracked.time[k]);
      x.push_back(e.position.x());
      y.push_back(e.position.y());
      z.push_back(e.position.z());
      v.push_back(e.velocity.norm());
    }
    j.push_back({{"task", m.task},
                 {"instance", m.instance},
                 {"style", m.style.empty() ? json(nullptr) : json(m.style)},
                 {"cost", m.cost},
                 {"planned_ok", m.planned_ok},
                 {"t_s", t},
                 {"x_m", x},
                 {"y_m", y},
                 {"z_m", z},
                 {"speed_m_s", v},
                 {"video", m.video_file.empty() ? json(nullptr) : json(m.video_file)}});
  }
  const Eigen::Vector3d& b = scenes.robot->base_position;
  run->Write("plot_data.json",
             json({{"base_position_m", {b.x(), b.y(), b.z()}}, {"motions", j}}).dump() + "\n");
}

}  // namespace

void WriteRunFiles(const ExperimentConfig& c, const RunScenes& scenes, const RunResults& r,
                   RunDir* run) {
  const std::vector<std::string> styles = StyleNames(c);
  json metrics;
  metrics["experiment"] = c.name;
  metrics["seed"] = c.seed;
  std::string csv;
  metrics["learning"] = LearningMetrics(c, r, &csv);
  run->Write("learning_curve.csv", csv);
  for (const std::string& kind : WeightedKinds(c, r)) {
    metrics[kind + "_weights"] = KindWeights(r, kind, false);
    metrics[kind + "_posterior_sd"] = KindWeights(r, kind, true);
  }
  metrics["motions"] = MotionMetrics(c, r, &csv);
  run->Write("motions.csv", csv);
  // The analysis has the participants the catch trials did not exclude (all without checks).
  const StudyResult included = Included(*r.study);
  WriteStudyRows(included, run);
  const StudyRows rows{included.ratings, included.choices, included.ranks};
  metrics.update(StudySummaries(rows, styles, c.costs), true);
  int kept1 = 0, kept2 = 0;
  for (const auto& p : r.study->study1_participants) kept1 += !p.excluded;
  for (const auto& p : r.study->study2_participants) kept2 += !p.excluded;
  metrics["study1"]["participants"] = kept1;
  metrics["study2"]["participants"] = kept2;
  std::string group;
  for (const std::string& k : c.costs) group += (group.empty() ? "" : ", ") + k;
  metrics["study1"]["design"] =
      "task between subjects (participant p sees task p mod #tasks); groups {" + group +
      "} per style and held-out instance";
  metrics["study2"]["design"] =
      "all within; per task instance and learned cost type, rank the motions of every style plus "
      "SSD for each style; score = n + 1 - position";
  metrics["participants"] = Participants(*r.study);
  metrics["standardization"] = {{"styles", styles}, {"mean", r.study->mean}, {"sd", r.study->sd}};
  metrics["plans"] = {{"total", r.summary->plans}, {"failed", r.summary->plans_failed}};
  metrics["warnings"] = r.summary->warnings;
  if (const std::string off = c.SimulatedStudiesOff(); !off.empty())
    metrics["simulated_studies"] = {{"off", true}, {"why", off}};
  run->Write("metrics.json", metrics.dump(1) + "\n");
  json stats;
  if (const std::string off = c.SimulatedStudiesOff(); !off.empty()) {
    stats = {{"simulated_studies", "off"}, {"why", off}, {"tests", json::array()}};
  } else {
    stats = StudyTests(rows, styles, c.LearnedCosts());
    stats["anova_study1"] = Study1Anova(rows, styles, c.costs);
    stats["agreement_study1"] = RatingAgreement(rows, styles);
    if (c.evaluation.participants.random_fraction > 0 ||
        c.evaluation.participants.check_fail_fraction > 0 || !c.online.catch_trials.empty())
      stats["crowd"] = CrowdEffect(c, *r.study, styles, stats);
  }
  run->Write("stats.json", stats.dump(1) + "\n");
  WriteWeights(c, r, run);
  WritePlotData(scenes, r, run);
}

}  // namespace stylecost
