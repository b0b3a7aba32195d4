// The `online:` section of an experiment file, or a file of its own (`stylecost study RUN_DIR
// --online FILE`): OnlineStudyConfig (learn/people/online_study.h) read strictly, every error
// "file:line: online.key: what was expected", exit 2.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "learn/people/online_study.h"
#include "tasks/yaml_util.h"

namespace stylecost {

// Reads the section at `n` (key names it: "online"); text files are resolved against the
// document's directory and must exist. Catch trials are checked against the run's styles and
// learned costs.
OnlineStudyConfig ReadOnlineStudy(const YamlReader& r, const YAML::Node& n, const std::string& key,
                                  const std::vector<std::string>& styles,
                                  const std::vector<std::string>& learned_costs);
nlohmann::json OnlineStudyJson(const OnlineStudyConfig& c);

// A file whose top level is the section's keys.
OnlineStudyConfig LoadOnlineStudyFile(const std::string& path,
                                      const std::vector<std::string>& styles,
                                      const std::vector<std::string>& learned_costs);
// The run's own: its manifest's config.online (the defaults when the run has none).
OnlineStudyConfig OnlineStudyOfRun(const std::string& run_dir,
                                   const std::vector<std::string>& styles,
                                   const std::vector<std::string>& learned_costs);

}  // namespace stylecost
