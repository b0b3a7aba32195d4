// Sweeps: many experiments from one file. A sweep file names a base experiment and overrides of
// its keys by dotted path (a grid, a list, or both); `Expand` resolves every point into a full
// experiment file (DIR/points/NNNN.yaml) and a manifest (DIR/sweep.json). Each point then runs
// on its own (`stylecost run --sweep DIR --index I`, tools/cli/sweep_commands.cc), driven by a
// local pool or a Slurm array; it records its status in
// DIR/status/NNNN.json, so that many processes never write one file. The file format is in
// experiments/sweeps/README.md.
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "learn/runner/experiment.h"

namespace stylecost {

struct SweepPoint {
  int index = 0;
  std::string name;  // the point's experiment name (name_pattern)
  nlohmann::json overrides = nlohmann::json::object();  // dotted path -> value
  std::string where;                                    // "sweep.yaml:line" of its first override
  std::string fingerprint;                              // SweepFingerprint of its experiment
};

struct Sweep {
  std::string file, base;         // paths as given / resolved
  std::vector<std::string> keys;  // swept dotted paths, in file order
  std::vector<SweepPoint> points;
};

// Called for each point as it is expanded, with its resolved experiment (valid for the call).
using SweepPointVisitor = std::function<void(const SweepPoint&, const ExperimentConfig&)>;

// Reads and expands a sweep file; every point is loaded as an experiment, so every error is
// found here: "sweep.yaml:line: grid.queries.strategy: ..." (InputError). The points keep their
// names, overrides and fingerprints, not their experiments (those go to `each`): memory grows
// by the manifest's entry per point, not by an experiment's.
Sweep LoadSweep(const std::string& path, const SweepPointVisitor& each = nullptr);

// Expands SWEEP_FILE into DIR: DIR/points/NNNN.yaml and DIR/sweep.json for a new DIR (an error
// in any point leaves no points/ and no sweep.json). An existing DIR of the same sweep (the
// same points and fingerprints) is left as it is (*created = false); another sweep is refused
// (InputError). Returns the sweep.
Sweep WriteSweep(const std::string& sweep_file, const std::string& dir, bool* created);

// DIR/sweep.json with every point's status refreshed from DIR/status/ and its run directory
// ("pending", "running", "complete", "failed"); written back atomically when write is set.
nlohmann::json ReadSweepManifest(const std::string& dir, bool write = false);

// True when DIR can take a new sweep: it is missing, or holds nothing but its lock and what an
// expansion that was killed left (points.partial/).
bool SweepDirEmpty(const std::string& dir);

// A short digest of Fingerprint(c): what the manifest records for each point.
std::string SweepFingerprint(const ExperimentConfig& c);
// The same digest of a run's recorded fingerprint (its manifest.json).
std::string FingerprintDigest(const std::string& fingerprint);

std::string SweepPointFile(int index);                 // "points/0003.yaml"
std::string SweepRunDir(const nlohmann::json& point);  // "runs/NAME"

// True when point `index` finished: its status says complete and its run directory holds a
// complete run of the same configuration.
bool SweepPointComplete(const std::string& dir, const nlohmann::json& point);

// Records a point's status in DIR/status/NNNN.json (atomically): status is running, complete
// or failed; extra fields (message, exit code, seconds, Slurm ids) are kept as given; host, pid
// and time are added.
void WriteSweepPointStatus(const std::string& dir, int index, const std::string& status,
                           nlohmann::json extra = nlohmann::json::object());

// Aggregates every complete point's metrics.json: DIR/sweep_metrics.csv (a row per point: its
// swept keys, status and key metrics) and DIR/sweep_data.json (for tools/cli/report.py --sweep).
// Returns the number of complete points.
int AggregateSweep(const std::string& dir);

}  // namespace stylecost
