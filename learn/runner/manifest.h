// A run's manifest.json: what ran (the resolved configuration and its fingerprint, the stylecost
// version and commit, the Debian packages, the host), its status, timings and every file.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "learn/runner/experiment.h"
#include "learn/runner/run_dir.h"

namespace stylecost {

struct ManifestState {
  std::string status;   // running | complete
  std::string started;  // ISO 8601, UTC
  nlohmann::json timing = nlohmann::json::object();
  RunSummary summary;
};

// Writes RUN/manifest.json atomically.
void WriteManifest(const RunDir& run, const ExperimentConfig& c, const ManifestState& s);

// Adds files (relative) to the manifest of the run in dir (the report script's plots).
void AddToManifest(const std::string& dir, const std::vector<std::string>& files);

std::string Iso8601Now();

// {stylecost_version, git_commit, git_dirty} of the source tree this program was built from.
nlohmann::json SourceVersion();  // "2026-12-16T06:19:16Z"

}  // namespace stylecost
