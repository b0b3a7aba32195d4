#include "tools/cli/report_script.h"

#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/file_util.h"
#include "core/process.h"
#include "learn/runner/anova.h"
#include "learn/runner/study_stats.h"

namespace stylecost {

namespace {

// Runs tools/cli/report.py with `args`; the files it wrote (its last stdout line), or nullopt.
std::optional<std::vector<std::string>> ReportPy(const std::vector<std::string>& args,
                                                 std::string* output) {
  const std::string script = std::string(STYLECOST_SOURCE_DIR) + "/tools/cli/report.py";
  // Debian's interpreter, where python3-matplotlib is installed.
  const std::string python = PathExists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  std::vector<std::string> argv{python, script};
  argv.insert(argv.end(), args.begin(), args.end());
  const ProgramRun run = RunProgram(argv, true);
  const std::string& out = run.output;
  if (output) *output = out;
  // The script prints the files it wrote as one JSON line at the end.
  const size_t nl = out.rfind('\n');
  const std::string last = nl == std::string::npos ? out : out.substr(nl + 1);
  const nlohmann::json j = nlohmann::json::parse(last, nullptr, false);
  if (run.exit_code != 0 || j.is_discarded() || !j.contains("files")) return std::nullopt;
  std::vector<std::string> files;
  for (const auto& f : j["files"]) files.push_back(f.get<std::string>());
  return files;
}

}  // namespace

std::optional<std::vector<std::string>> RunReportScript(const std::string& run_dir, bool plots,
                                                        bool report, std::string* output) {
  std::vector<std::string> args{run_dir};
  if (!plots) args.push_back("--no-plots");
  if (!report) args.push_back("--no-report");
  return ReportPy(args, output);
}

std::optional<std::vector<std::string>> RunBenchQueriesPlots(const std::string& dir,
                                                             std::string* output) {
  return ReportPy({"--bench-queries", dir}, output);
}

std::optional<std::vector<std::string>> RunSweepPlots(const std::string& dir, std::string* output) {
  return ReportPy({"--sweep", dir}, output);
}

void AddHumanStats(const std::string& run_dir, const nlohmann::json& crowd) {
  const std::string metrics_path = run_dir + "/metrics.json";
  const nlohmann::json metrics = ReadJsonFile(metrics_path, "the run's metrics");
  std::vector<std::string> styles, learned;
  ReadingJson(metrics_path, "the run's metrics", [&] {
    styles = metrics.at("standardization").at("styles").get<std::vector<std::string>>();
    for (const auto& m : metrics.at("motions")) {
      const std::string c = m.at("cost");
      if (c != "ssd" && std::find(learned.begin(), learned.end(), c) == learned.end())
        learned.push_back(c);
    }
  });
  std::vector<std::string> costs = learned;
  costs.push_back("ssd");
  const StudyRows rows = ReadStudyRows(run_dir + "/human");
  nlohmann::json h = StudyTests(rows, styles, learned);
  h["summary"] = StudySummaries(rows, styles, costs);
  h["anova_study1"] = Study1Anova(rows, styles, costs);
  h["agreement_study1"] = RatingAgreement(rows, styles);
  if (!crowd.is_null()) h["crowd"] = crowd;
  const std::string path = run_dir + "/stats.json";
  nlohmann::json st = ReadJsonFile(path, "the run's statistics");
  if (!st.is_object()) throw InputError(path + ": expected a JSON object (the run's statistics)");
  st["human"] = h;
  WriteFileAtomic(path, st.dump(1) + "\n");
}

}  // namespace stylecost
