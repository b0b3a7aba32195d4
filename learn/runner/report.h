// The run's data files from its results: metrics.json (learning curves, learned weights,
// motions, study summaries, participants), learning_curve.csv, motions.csv, the studies' raw
// rows (study1_ratings.csv, study1_choices.csv, study2_ranks.csv), weights.csv and .md,
// plot_data.json and stats.json (the tests). Plots and report.html are tools/cli/report.py's.
#pragma once

#include <string>
#include <vector>

#include "learn/runner/evaluation.h"
#include "learn/runner/experiment.h"
#include "learn/runner/heldout_pool.h"
#include "learn/runner/learning_jobs.h"
#include "learn/runner/simulated_study.h"

namespace stylecost {

struct RunResults {
  const HeldOutPool* pool = nullptr;
  const LearnedCosts* learned = nullptr;
  const Evaluation* evaluation = nullptr;
  const std::vector<Stimulus>* stimuli = nullptr;  // per evaluation motion
  const StudyResult* study = nullptr;
  const RunSummary* summary = nullptr;  // plans and warnings
};

void WriteRunFiles(const ExperimentConfig& c, const RunScenes& scenes, const RunResults& r,
                   RunDir* run);

}  // namespace stylecost
