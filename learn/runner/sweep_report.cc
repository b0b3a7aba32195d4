// A sweep's aggregation: sweep_metrics.csv over its complete points (the plots and sweep.html
// are tools/cli/report.py's).
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "core/error.h"
#include "core/file_util.h"
#include "core/fnv.h"
#include "learn/runner/manifest.h"
#include "learn/runner/sweep.h"
#include "tasks/yaml_util.h"

namespace stylecost {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string Text(const json& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number_float()) {
    char b[32];
    std::snprintf(b, sizeof b, "%.6g", v.get<double>());
    return b;
  }
  return v.dump();
}

// The key metrics of one run's metrics.json, as (column, value) in a stable order.
std::vector<std::pair<std::string, json>> KeyMetrics(const json& m) {
  std::vector<std::pair<std::string, json>> out;
  out.push_back({"plans_total", m["plans"].value("total", 0)});
  out.push_back({"plans_failed", m["plans"].value("failed", 0)});
  for (const auto& l : m.value("learning", json::array())) {
    const std::string k = l.value("style", "") + "." + l.value("cost", "");
    out.push_back({k + ".labels", l.value("labels", 0)});
    out.push_back({k + ".heldout_accuracy", l.value("heldout_accuracy", json())});
  }
  const json s1 = m.value("study1", json::object());
  for (const auto& f : s1.value("forced_choice", json::array()))
    out.push_back({f.value("style", "") + "." + f.value("cost", "") + ".study1_chosen",
                   f.value("fraction", json())});
  for (const auto& f : s1.value("style_rating", json::array()))
    out.push_back({f.value("style", "") + "." + f.value("cost", "") + ".study1_rating",
                   f.value("mean", json())});
  const json s2 = m.value("study2", json::object());
  for (const auto& f : s2.value("ranking_score", json::array()))
    out.push_back({f.value("style", "") + "." + f.value("cost", "") + ".study2_score",
                   f.value("mean", json())});
  return out;
}

}  // namespace

int AggregateSweep(const std::string& dir) {
  const json m = ReadSweepManifest(dir, true);
  const std::vector<std::string> keys =
      ReadingJson(dir + "/sweep.json", "the sweep's manifest",
                  [&] { return m.value("keys", std::vector<std::string>{}); });
  std::vector<std::string> cols;
  std::set<std::string> seen;
  std::vector<std::map<std::string, json>> rows;
  int complete = 0;
  for (const auto& p : m["points"]) {
    std::map<std::string, json> row;
    if (p["status"] == "complete") {
      const std::string mp = dir + "/" + SweepRunDir(p) + "/metrics.json";
      const json metrics = ReadJsonFile(mp, "a sweep point's metrics");
      for (auto& [k, v] :
           ReadingJson(mp, "a sweep point's metrics", [&] { return KeyMetrics(metrics); })) {
        if (seen.insert(k).second) cols.push_back(k);
        row[k] = v;
      }
      ++complete;
    }
    rows.push_back(row);
  }
  std::string csv = "index,name,status";
  for (const auto& k : keys) csv += "," + CsvField(k);
  for (const auto& c : cols) csv += "," + CsvField(c);
  csv += "\n";
  for (size_t i = 0; i < rows.size(); ++i) {
    const json& p = m["points"][i];
    csv += std::to_string(p.value("index", 0)) + "," + CsvField(p.value("name", "")) + "," +
           p.value("status", "");
    for (const auto& k : keys)
      csv += "," + (p["overrides"].contains(k) ? CsvField(Text(p["overrides"][k])) : "");
    for (const auto& c : cols) {
      const auto it = rows[i].find(c);
      csv += "," + (it == rows[i].end() || it->second.is_null() ? "" : CsvField(Text(it->second)));
    }
    csv += "\n";
  }
  WriteFileAtomic(dir + "/sweep_metrics.csv", csv);
  return complete;
}

}  // namespace stylecost
