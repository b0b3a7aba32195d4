// Runs tools/cli/report.py (Debian's python3, matplotlib) on a run directory: plots/*.png and
// report.html from the run's data files (it computes no statistic: stats.json and metrics.json
// hold them). Arguments go as an argv vector, no shell.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace stylecost {

// Returns the files it wrote (relative), or nullopt when it failed (*output holds what it
// printed).
std::optional<std::vector<std::string>> RunReportScript(const std::string& run_dir, bool plots,
                                                        bool report, std::string* output);

// Plots of a `stylecost bench-queries` directory (DIR/plots/*.png); nullopt when the script
// failed (its output in *output).
std::optional<std::vector<std::string>> RunBenchQueriesPlots(const std::string& dir,
                                                             std::string* output);

// Plots and page of a sweep directory (DIR/plots/*.png, DIR/sweep.html) from DIR/sweep.json,
// DIR/sweep_metrics.csv and the points' metrics.json; nullopt when the script failed.
std::optional<std::vector<std::string>> RunSweepPlots(const std::string& dir, std::string* output);

// Adds the human study's statistics (from RUN/human/*.csv) to RUN/stats.json as "human":
// the tests and the summaries, computed by learn/runner/study_stats, the paper's ANOVA and the
// raters' agreement (learn/runner/anova.h), and `crowd` (the export's exclusions and test-retest
// figures) when given.
void AddHumanStats(const std::string& run_dir, const nlohmann::json& crowd = nullptr);

}  // namespace stylecost
