#include "tools/report_script.h"

#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/file_util.h"
#include "learn/runner/study_stats.h"

namespace stylecost {

std::optional<std::vector<std::string>> RunReportScript(const std::string& run_dir, bool plots,
                                                        bool report, std::string* output) {
  const std::string script = std::string(STYLECOST_SOURCE_DIR) + "/tools/report.py";
  // Debian's interpreter, where python3-matplotlib is installed.
  const std::string python =
      std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  std::vector<std::string> argv{python, script, run_dir};
  if (!plots) argv.push_back("--no-plots");
  if (!report) argv.push_back("--no-report");
  int fds[2];
  if (pipe(fds) != 0) return std::nullopt;
  std::fflush(stdout);
  std::fflush(stderr);
  const pid_t pid = fork();
  if (pid < 0) return std::nullopt;
  if (pid == 0) {
    dup2(fds[1], 1);
    dup2(fds[1], 2);
    close(fds[0]);
    close(fds[1]);
    std::vector<char*> args;
    for (auto& a : argv) args.push_back(a.data());
    args.push_back(nullptr);
    execvp(args[0], args.data());
    _exit(127);
  }
  close(fds[1]);
  std::string out;
  char buf[4096];
  ssize_t n;
  while ((n = read(fds[0], buf, sizeof buf)) > 0) out.append(buf, n);
  close(fds[0]);
  int st = 0;
  waitpid(pid, &st, 0);
  while (!out.empty() && out.back() == '\n') out.pop_back();
  if (output) *output = out;
  // The script prints the files it wrote as one JSON line at the end.
  const size_t nl = out.rfind('\n');
  const std::string last = nl == std::string::npos ? out : out.substr(nl + 1);
  const nlohmann::json j = nlohmann::json::parse(last, nullptr, false);
  if (!WIFEXITED(st) || WEXITSTATUS(st) != 0 || j.is_discarded() || !j.contains("files"))
    return std::nullopt;
  std::vector<std::string> files;
  for (const auto& f : j["files"]) files.push_back(f.get<std::string>());
  return files;
}

void AddHumanStats(const std::string& run_dir) {
  const nlohmann::json metrics = ReadJsonFile(run_dir + "/metrics.json", "the run's metrics");
  const std::vector<std::string> styles = metrics.at("standardization").at("styles");
  std::vector<std::string> learned;
  for (const auto& m : metrics.at("motions")) {
    const std::string c = m.at("cost");
    if (c != "ssd" && std::find(learned.begin(), learned.end(), c) == learned.end())
      learned.push_back(c);
  }
  std::vector<std::string> costs = learned;
  costs.push_back("ssd");
  const StudyRows rows = ReadStudyRows(run_dir + "/human");
  nlohmann::json h = StudyTests(rows, styles, learned);
  h["summary"] = StudySummaries(rows, styles, costs);
  const std::string path = run_dir + "/stats.json";
  nlohmann::json st = ReadJsonFile(path, "the run's statistics");
  st["human"] = h;
  WriteFileAtomic(path, st.dump(1) + "\n");
}

}  // namespace stylecost
