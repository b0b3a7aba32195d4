#include "learn/runner/online_config.h"

#include <filesystem>

#include "core/error.h"
#include "core/file_util.h"
#include "learn/runner/config_io.h"

namespace stylecost {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

// The key of a "field: message" error, for its line.
YAML::Node FieldNode(const YAML::Node& n, const std::string& err) {
  const std::string field = err.substr(0, err.find(':'));
  const std::string head = field.substr(0, field.find_first_of(".["));
  return n[head].IsDefined() ? n[head] : n;
}

}  // namespace

OnlineStudyConfig ReadOnlineStudy(const YamlReader& r, const YAML::Node& n, const std::string& key,
                                  const std::vector<std::string>& styles,
                                  const std::vector<std::string>& learned_costs) {
  OnlineStudyConfig c;
  YamlIn in(r, n, key);
  c.Visit(in);
  in.Custom("comprehension", [&](const YamlReader& rr, const YAML::Node& l, const std::string& k) {
    if (!l.IsSequence()) rr.Fail(l, k, "expected a list of {question, choices, answer}");
    for (size_t i = 0; i < l.size(); ++i) {
      const std::string ki = k + "[" + std::to_string(i) + "]";
      YamlIn q(rr, l[i], ki);
      ComprehensionItem item;
      q("question", item.question);
      q("choices", item.choices);
      q("answer", item.answer, Rule::AtLeast(0));
      for (const char* req : {"question", "choices", "answer"}) q.Require(req);
      q.Finish();
      c.comprehension.push_back(item);
    }
  });
  in.Custom("catch_trials", [&](const YamlReader& rr, const YAML::Node& l, const std::string& k) {
    if (!l.IsSequence()) rr.Fail(l, k, "expected a list of {kind, style, cost, choose}");
    for (size_t i = 0; i < l.size(); ++i) {
      const std::string ki = k + "[" + std::to_string(i) + "]";
      YamlIn q(rr, l[i], ki);
      CatchTrial t;
      q.OneOf("kind", t.kind, {"identical", "instructed"});
      q("style", t.style);
      q("cost", t.cost);
      q("choose", t.choose, Rule::Range(1, 2));
      q.Finish();
      c.catch_trials.push_back(t);
    }
  });
  in.Finish();
  const std::string base = fs::path(r.path()).parent_path().string();
  for (auto [field, path] : {std::pair{"consent_file", &c.consent_file},
                             std::pair{"instructions_file", &c.instructions_file}}) {
    if (path->empty()) continue;
    fs::path p(*path);
    if (p.is_relative()) p = fs::path(base) / p;
    if (!PathExists(p.string())) r.Fail(n[field], key + "." + field, "no such file: " + p.string());
    *path = fs::absolute(p).lexically_normal().string();
  }
  if (const std::string e = ApplyPlatformPreset(&c, n["require_id"].IsDefined()); !e.empty())
    r.Fail(FieldNode(n, e), key + "." + e.substr(0, e.find(':')), e.substr(e.find(':') + 2));
  if (const std::string e = CheckCatchTrials(c, styles, learned_costs); !e.empty()) {
    const size_t b = e.find('[') + 1;
    const size_t i = std::stoul(e.substr(b, e.find(']') - b));
    const std::string field = e.substr(e.find('.') + 1, e.find(':') - e.find('.') - 1);
    const YAML::Node item = n["catch_trials"][i];
    r.Fail(item[field].IsDefined() ? item[field] : item, key + "." + e.substr(0, e.find(':')),
           e.substr(e.find(':') + 2));
  }
  return c;
}

json OnlineStudyJson(const OnlineStudyConfig& c) {
  JsonOut o;
  OnlineStudyConfig copy = c;
  copy.Visit(o);
  json j = o.json();
  j["comprehension"] = json::array();
  for (const auto& q : c.comprehension)
    j["comprehension"].push_back(
        {{"question", q.question}, {"choices", q.choices}, {"answer", q.answer}});
  j["catch_trials"] = json::array();
  for (const auto& t : c.catch_trials) {
    json x = {{"kind", t.kind}, {"cost", t.cost}};
    if (!t.style.empty()) x["style"] = t.style;
    if (t.kind == "instructed") x["choose"] = t.choose;
    j["catch_trials"].push_back(x);
  }
  return j;
}

OnlineStudyConfig LoadOnlineStudyFile(const std::string& path,
                                      const std::vector<std::string>& styles,
                                      const std::vector<std::string>& learned_costs) {
  const YamlReader r(path);
  if (!r.root().IsMap()) r.Fail(r.root(), "online", "expected a mapping of the online keys");
  return ReadOnlineStudy(r, r.root(), "online", styles, learned_costs);
}

OnlineStudyConfig OnlineStudyOfRun(const std::string& run_dir,
                                   const std::vector<std::string>& styles,
                                   const std::vector<std::string>& learned_costs) {
  const YamlReader r(run_dir + "/manifest.json");  // JSON is YAML: lines stay right
  const YAML::Node cfg = r.root()["config"];
  if (!cfg.IsMap() || !cfg["online"].IsDefined()) {
    OnlineStudyConfig c;
    ApplyPlatformPreset(&c, false);
    return c;
  }
  return ReadOnlineStudy(r, cfg["online"], "config.online", styles, learned_costs);
}

}  // namespace stylecost
