// Shared helpers of the runner's experiment tests: a small experiment, and the message a bad
// file gives.
#pragma once

#include <catch2/catch.hpp>
#include <filesystem>
#include <string>

#include "core/error.h"
#include "core/file_util.h"
#include "learn/runner/experiment_config.h"
#include "tests/test_util.h"

namespace stylecost::test {

inline const char* const kSmall = R"(name: small
seed: 3
tasks:
  - task: handover
styles:
  - name: sad
    labels: 8
costs: [featurized, neural, ssd]
evaluation:
  heldout_pairs: 10
  study1_participants: 10
  study2_participants: 5
output:
  plots: false
  report: false
)";

inline std::string Slurp(const std::filesystem::path& p) { return ReadFile(p.string()); }

// The message LoadExperiment gives for a file with this text.
inline std::string ConfigError(const std::string& text) {
  const std::filesystem::path d = TempDir("stylecost_experiment_config");
  const std::string path = WriteText(d, "bad.yaml", text);
  try {
    LoadExperiment(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

inline std::string Replace(std::string s, const std::string& from, const std::string& to) {
  const size_t p = s.find(from);
  REQUIRE(p != std::string::npos);
  return s.replace(p, from.size(), to);
}

}  // namespace stylecost::test
