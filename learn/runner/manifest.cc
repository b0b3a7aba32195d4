#include "learn/runner/manifest.h"

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <cctype>
#include <cstdio>
#include <ctime>
#include <set>

#include "core/file_util.h"
#include "core/process.h"
#include "learn/kinds/neural.h"
#include "tasks/robot_file.h"

namespace stylecost {
namespace {

// A program's stdout (no shell), empty when it cannot run.
std::string Output(const std::vector<std::string>& argv) { return RunProgram(argv, false).output; }

}  // namespace

std::string Iso8601Now() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

nlohmann::json SourceVersion() {
  const std::string src = STYLECOST_SOURCE_DIR;
  std::string commit = Output({"git", "-C", src, "rev-parse", "HEAD"});
  while (!commit.empty() && std::isspace(static_cast<unsigned char>(commit.back())))
    commit.pop_back();
  return {{"stylecost_version", STYLECOST_VERSION},
          {"git_commit", commit},
          {"git_dirty",
           !Output({"git", "-C", src, "status", "--porcelain", "--untracked-files=no"}).empty()}};
}

void WriteManifest(const RunDir& run, const ExperimentConfig& c, const ManifestState& s) {
  nlohmann::json m;
  m["format"] = "stylecost.run";
  m["version"] = 1;
  m["status"] = s.status;
  m.update(SourceVersion());
  m["experiment_file"] = c.file;
  m["config"] = ToJson(c);
  m["config"]["output"]["dir"] = run.dir();
  m["fingerprint"] = Fingerprint(c);
  if (const std::string h = PretrainedBodyHash(c); !h.empty())
    m["neural_body"] = {{"path", NeuralOptions(c.train).pretrained}, {"fnv1a", h}};
  try {
    const RobotSpec robot = ReadRobotFile(ResolveRobotPath(c.robot, c.file));
    m["robot"] = {{"name", robot.name},
                  {"file", robot.file},
                  {"model", robot.model},
                  {"fnv1a", RobotHash(robot)}};
  } catch (const InputError&) {
    m["robot"] = {{"name", c.robot}};  // a scene with its own arm
  }
  m["seed"] = c.seed;
  m["started"] = s.started;
  if (s.status != "running") m["finished"] = Iso8601Now();
  m["libraries"] = {
      {"mujoco", mj_version()},
      {"eigen", std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) +
                    "." + std::to_string(EIGEN_MINOR_VERSION)},
      {"nlohmann_json", std::to_string(NLOHMANN_JSON_VERSION_MAJOR) + "." +
                            std::to_string(NLOHMANN_JSON_VERSION_MINOR) + "." +
                            std::to_string(NLOHMANN_JSON_VERSION_PATCH)}};
  static const std::string debian =
      Output({"dpkg-query", "-W", "-f=${Package}=${Version} ", "libmujoco-dev",
              "coinor-libipopt-dev", "libfcl-dev", "libyaml-cpp-dev", "libeigen3-dev",
              "libavcodec-dev", "libosmesa6-dev", "python3-matplotlib", "python3-scipy"});
  m["debian_packages"] = debian;
  m["host"] = Output({"uname", "-srm"});
  m["files"] = std::vector<std::string>(run.files().begin(), run.files().end());
  m["timing"] = s.timing;
  m["summary"] = {{"labels_asked", s.summary.labels_asked},
                  {"labels_replayed", s.summary.labels_replayed},
                  {"plans", s.summary.plans},
                  {"plans_failed", s.summary.plans_failed},
                  {"warnings", s.summary.warnings}};
  WriteFileAtomic(run.Path("manifest.json"), m.dump(1) + "\n");
}

void AddToManifest(const std::string& dir, const std::vector<std::string>& files) {
  const std::string path = dir + "/manifest.json";
  nlohmann::json m = ReadJsonFile(path, "the run's manifest");
  if (!m.is_object()) throw InputError(path + ": expected a JSON object (the run's manifest)");
  std::set<std::string> all;
  ReadingJson(path, "the run's manifest", [&] {
    for (const auto& f : m.value("files", nlohmann::json::array()))
      all.insert(f.get<std::string>());
  });
  for (const auto& f : files) all.insert(f);
  m["files"] = std::vector<std::string>(all.begin(), all.end());
  WriteFileAtomic(path, m.dump(1) + "\n");
}

}  // namespace stylecost
