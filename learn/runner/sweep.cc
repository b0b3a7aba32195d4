#include "learn/runner/sweep.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include "core/dir_lock.h"
#include "core/error.h"
#include "core/file_util.h"
#include "core/fnv.h"
#include "core/names.h"
#include "learn/runner/manifest.h"
#include "tasks/yaml_util.h"

namespace stylecost {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// One override: a dotted path (as the experiment loader names keys), its value, its line.
struct Override {
  std::string path;
  YAML::Node value;
  std::string where;  // "sweep.yaml:12"
  int line = 1;
};

std::string Where(const YamlReader& r, const YAML::Node& n) {
  return r.path() + ":" + std::to_string(n.Mark().line >= 0 ? n.Mark().line + 1 : 1);
}

// "styles[0].labels" -> {("styles", {0}), ("labels", {})}; empty on a malformed path. Read
// character by character (std::regex recursed once per character and overflowed the stack on a
// 30,000-character key); indices above kMaxIndex are malformed (no list is that long).
struct Segment {
  std::string key;
  std::vector<size_t> indices;
};
constexpr size_t kMaxIndex = 100000000;
std::vector<Segment> ParsePath(const std::string& path) {
  const auto letter = [](char c) {
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_';
  };
  const auto digit = [](char c) { return c >= '0' && c <= '9'; };
  std::vector<Segment> out;
  size_t i = 0;
  while (true) {
    Segment s;
    if (i >= path.size() || !letter(path[i])) return {};
    while (i < path.size() && (letter(path[i]) || digit(path[i]))) s.key += path[i++];
    while (i < path.size() && path[i] == '[') {
      ++i;
      size_t v = 0, n = 0;
      while (i < path.size() && digit(path[i])) {
        v = v * 10 + static_cast<size_t>(path[i++] - '0');
        if (v > kMaxIndex) return {};
        ++n;
      }
      if (n == 0 || i >= path.size() || path[i] != ']') return {};
      ++i;
      s.indices.push_back(v);
    }
    out.push_back(std::move(s));
    if (i == path.size()) return out;
    if (path[i] != '.') return {};
    ++i;
  }
}

// Sets path in the base document to the override's value. Missing mappings on the way are
// created (the loader then says whether the key exists); lists must already hold the entry.
void Apply(const Override& o, YAML::Node root) {
  const std::string& key = o.path;
  const std::vector<Segment> segs = ParsePath(o.path);
  const auto fail = [&](const std::string& msg) {
    throw InputError(o.where + ": " + Excerpt(key) + ": " + msg);
  };
  if (segs.empty())
    fail(
        "expected a dotted key path such as styles[0].labels or queries.strategy (letters, "
        "digits and '_', list indices up to " +
        std::to_string(kMaxIndex) + ")");
  YAML::Node cur = root;
  std::string at;
  for (size_t s = 0; s < segs.size(); ++s) {
    const Segment& g = segs[s];
    at += (at.empty() ? "" : ".") + g.key;
    if (!cur.IsMap()) fail(at + " is not inside a mapping of the base experiment");
    const bool last = s + 1 == segs.size();
    if (last && g.indices.empty()) {
      cur[g.key] = YAML::Clone(o.value);  // a copy: assigning the node itself would merge the
      // sweep document's node memory into every point's (quadratic time)
      return;
    }
    YAML::Node next = cur[g.key];
    if (!next.IsDefined()) {
      if (!g.indices.empty())
        fail("the base experiment has no list " + at +
             " to index (only entries it lists can "
             "be overridden)");
      cur[g.key] = YAML::Node(YAML::NodeType::Map);
      next.reset(cur[g.key]);
    }
    for (size_t k = 0; k < g.indices.size(); ++k) {
      const size_t i = g.indices[k];
      if (!next.IsSequence() || i >= next.size())
        fail(at + ": the base experiment's " + at + " has " +
             (next.IsSequence() ? std::to_string(next.size()) + " entries" : "no list") +
             ", no entry " + std::to_string(i));
      at += "[" + std::to_string(i) + "]";
      if (last && k + 1 == g.indices.size()) {
        next[i] = YAML::Clone(o.value);
        return;
      }
      YAML::Node item = next[i];
      next.reset(item);
    }
    cur.reset(next);
  }
}

std::string ScalarText(const YAML::Node& n) {
  if (n.IsScalar()) return n.Scalar();
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

json ToJsonValue(const YAML::Node& n) {
  if (n.IsScalar()) {
    const std::string s = n.Scalar();
    if (n.Tag() != "!") {  // plain: a number or a bool when it reads as one
      try {
        size_t pos = 0;
        const long long i = std::stoll(s, &pos);
        if (pos == s.size()) return i;
      } catch (...) {
      }
      try {
        size_t pos = 0;
        const double d = std::stod(s, &pos);
        if (pos == s.size()) return d;
      } catch (...) {
      }
      if (s == "true") return true;
      if (s == "false") return false;
    }
    return s;
  }
  if (n.IsSequence()) {
    json a = json::array();
    for (const auto& x : n) a.push_back(ToJsonValue(x));
    return a;
  }
  if (n.IsMap()) {
    json o = json::object();
    for (const auto& kv : n) o[kv.first.Scalar()] = ToJsonValue(kv.second);
    return o;
  }
  return nullptr;
}

// An error of the point's experiment, said at the sweep file's line of the override it is
// about, or (a check across keys) at the point's first override with the base file's line.
[[noreturn]] void Rethrow(const InputError& e, const std::string& base,
                          const std::vector<Override>& ov, int index) {
  std::string msg = e.what();
  std::string rest = msg;
  if (rest.rfind(base + ":", 0) == 0) {
    rest = rest.substr(base.size() + 1);
    const size_t colon = rest.find(": ");
    if (colon != std::string::npos && rest.find_first_not_of("0123456789") == colon)
      rest = rest.substr(colon + 2);
    else
      rest = msg;
  }
  for (const auto& o : ov) {
    const std::string& p = o.path;
    if (rest.rfind(p + ":", 0) == 0 || rest.rfind(p + ".", 0) == 0 || rest.rfind(p + "[", 0) == 0)
      throw InputError(o.where + ": " + rest + " (point " + std::to_string(index) + ")");
  }
  const std::string where = ov.empty() ? std::string("?") : ov.front().where;
  std::string what;
  for (const auto& o : ov)
    what += (what.empty() ? "" : ", ") + Excerpt(o.path) + "=" + Excerpt(ScalarText(o.value));
  throw InputError(where + ": point " + std::to_string(index) + " (" + what + "): " + msg);
}

std::string Hex(uint64_t h) {
  char b[20];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(h));
  return b;
}

std::string PointName(const std::string& pattern, const std::string& base_name, int index,
                      const std::vector<Override>& ov, const std::string& where) {
  std::string out;
  for (size_t i = 0; i < pattern.size(); ++i) {
    if (pattern[i] != '{') {
      out += pattern[i];
      continue;
    }
    const size_t close = pattern.find('}', i);
    if (close == std::string::npos)
      throw InputError(where + ": name_pattern: unclosed '{' in '" + pattern + "'");
    const std::string key = pattern.substr(i + 1, close - i - 1);
    i = close;
    if (key == "index") {
      char b[16];
      std::snprintf(b, sizeof b, "%04d", index);
      out += b;
      continue;
    }
    if (key == "name") {
      out += base_name;
      continue;
    }
    const auto it =
        std::find_if(ov.begin(), ov.end(), [&](const Override& o) { return o.path == key; });
    if (it == ov.end())
      throw InputError(where + ": name_pattern: {" + key +
                       "} is neither {index}, {name} nor a key this point overrides");
    out += ScalarText(it->value);
  }
  for (char& ch : out)
    if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '_' && ch != '-' && ch != '.')
      ch = '_';
  if (const std::string e = NameError(out, NameKind::kDirectory, kMaxPointNameLength); !e.empty())
    throw InputError(where + ": name_pattern: point " + std::to_string(index) + "'s name '" +
                     Excerpt(out) + "': " + e);
  return out;
}

std::vector<Override> ReadOverrides(const YamlReader& r, const YAML::Node& map,
                                    const std::string& key) {
  if (!map.IsMap()) r.Fail(map, key, "expected a mapping of dotted key paths to values");
  std::vector<Override> out;
  for (const auto& kv : map) {
    if (!kv.first.IsScalar()) r.Fail(kv.first, key, "keys must be dotted key paths (text)");
    const std::string path = kv.first.Scalar();
    if (path.size() > 1000)
      r.Fail(kv.first, key + "." + Excerpt(path),
             "expected a dotted key path of at most 1000 characters, got " +
                 std::to_string(path.size()));
    for (const auto& o : out)
      if (o.path == path) r.Fail(kv.first, key + "." + path, "listed twice");
    out.push_back({path, kv.second, Where(r, kv.first), kv.first.Mark().line + 1});
  }
  return out;
}

}  // namespace

std::string SweepPointFile(int index) {
  char b[32];
  std::snprintf(b, sizeof b, "points/%04d.yaml", index);
  return b;
}

std::string FingerprintDigest(const std::string& fingerprint) { return Hex(Fnv1a(0, fingerprint)); }

std::string SweepFingerprint(const ExperimentConfig& c) {
  return FingerprintDigest(Fingerprint(c));
}

std::string SweepRunDir(const json& point) { return "runs/" + point.at("name").get<std::string>(); }

namespace {

// A sweep file's grid (each key with its values; their order is the point order, the first key
// varying slowest) and list entries; the swept keys go to s->keys.
struct SweepAxes {
  std::vector<std::pair<Override, std::vector<YAML::Node>>> grid;
  std::vector<std::vector<Override>> list;
};

SweepAxes ReadAxes(const YamlReader& r, const YAML::Node& root, Sweep* s) {
  SweepAxes ax;
  if (root["grid"]) {
    for (const Override& o : ReadOverrides(r, root["grid"], "grid")) {
      if (!o.value.IsSequence() || o.value.size() == 0)
        throw InputError(o.where + ": grid." + o.path + ": expected a non-empty list of values");
      std::vector<YAML::Node> values(o.value.begin(), o.value.end());
      ax.grid.push_back({o, values});
      s->keys.push_back(o.path);
    }
  }
  if (root["list"]) {
    const YAML::Node l = root["list"];
    if (!l.IsSequence() || l.size() == 0)
      r.Fail(l, "list", "expected a non-empty list of mappings (dotted key path: value)");
    for (size_t i = 0; i < l.size(); ++i) {
      const std::string k = "list[" + std::to_string(i) + "]";
      ax.list.push_back(ReadOverrides(r, l[i], k));
      for (const auto& o : ax.list.back()) {
        for (const auto& g : ax.grid)
          if (g.first.path == o.path)
            throw InputError(o.where + ": " + k + "." + o.path + ": also swept in grid");
        if (std::find(s->keys.begin(), s->keys.end(), o.path) == s->keys.end())
          s->keys.push_back(o.path);
      }
    }
  }
  if (ax.grid.empty() && ax.list.empty()) r.Fail(root, "sweep", "expected grid, list or both");
  if (ax.list.empty()) ax.list.push_back({});
  return ax;
}

// The overrides of grid combination c (mixed radix, the last key fastest).
std::vector<Override> GridOverrides(const YamlReader& r, const SweepAxes& ax, size_t c) {
  std::vector<Override> out(ax.grid.size());
  for (size_t g = ax.grid.size(); g-- > 0;) {
    const auto& values = ax.grid[g].second;
    Override o = ax.grid[g].first;
    o.value = values[c % values.size()];
    o.where = Where(r, o.value);
    c /= values.size();
    out[g] = o;
  }
  return out;
}

}  // namespace

Sweep LoadSweep(const std::string& path, const SweepPointVisitor& each) {
  const YamlReader r(path);
  const YAML::Node root = r.root();
  r.ExpectMap(root, "sweep", {"base", "name_pattern", "grid", "list", "description"});
  Sweep s;
  s.file = path;
  const std::string base = r.String(r.Required(root, "", "base"), "base");
  fs::path bp(base);
  if (bp.is_relative()) bp = fs::path(path).parent_path() / bp;
  s.base = bp.lexically_normal().string();
  if (!PathExists(s.base)) r.Fail(root["base"], "base", "experiment file not found: " + s.base);
  if (IsDirectory(s.base))
    r.Fail(root["base"], "base", "expected an experiment file, got a directory: " + s.base);
  const std::string pattern =
      root["name_pattern"] ? r.String(root["name_pattern"], "name_pattern") : "{name}-{index}";
  const std::string pattern_where = root["name_pattern"] ? Where(r, root["name_pattern"]) : path;
  const SweepAxes ax = ReadAxes(r, root, &s);
  size_t combos = 1;
  for (const auto& g : ax.grid) {
    combos *= g.second.size();
    if (combos > 100000) break;  // (and no overflow with many axes)
  }
  if (combos * ax.list.size() > 100000) r.Fail(root, "sweep", "expands to more than 100000 points");
  std::map<std::string, int> names;
  for (const auto& entry : ax.list)
    for (size_t c = 0; c < combos; ++c) {
      std::vector<Override> ov = entry;
      const std::vector<Override> g_ov = GridOverrides(r, ax, c);
      ov.insert(ov.begin(), g_ov.begin(), g_ov.end());
      SweepPoint p;
      p.index = static_cast<int>(s.points.size());
      const YamlReader base_r(s.base);  // parsed afresh per point: its own nodes and lines
      YAML::Node doc = base_r.root();
      if (!doc.IsMap()) base_r.Fail(doc, "experiment", "expected a mapping");
      for (const auto& o : ov) {
        Apply(o, doc);
        p.overrides[o.path] = ToJsonValue(o.value);
      }
      const std::string base_name =
          doc["name"] && doc["name"].IsScalar() ? doc["name"].Scalar() : "";
      p.name = PointName(pattern, base_name, p.index, ov, pattern_where);
      if (names.count(p.name))
        throw InputError(pattern_where + ": name_pattern: points " + std::to_string(names[p.name]) +
                         " and " + std::to_string(p.index) + " are both named '" + p.name +
                         "' (add {index} or a swept key)");
      names[p.name] = p.index;
      doc["name"] = p.name;
      p.where = ov.empty() ? path : ov.front().where;
      ExperimentConfig config;
      try {
        config = LoadExperiment(YamlReader(s.base, doc));
      } catch (const InputError& e) {
        Rethrow(e, s.base, ov, p.index);
      }
      p.fingerprint = SweepFingerprint(config);
      if (each) each(p, config);  // the config lives for this call only: memory stays flat
      s.points.push_back(std::move(p));
    }
  return s;
}

bool SweepDirEmpty(const std::string& dir) {
  return !IsDirectory(dir) || EmptyButLock(dir, "points.partial");
}

Sweep WriteSweep(const std::string& sweep_file, const std::string& dir, bool* created) {
  *created = false;
  const std::string manifest = dir + "/sweep.json";
  const auto entry = [](const SweepPoint& p) {
    return json{{"index", p.index},
                {"name", p.name},
                {"overrides", p.overrides},
                {"file", SweepPointFile(p.index)},
                {"run_dir", "runs/" + p.name},
                {"fingerprint", p.fingerprint},
                {"where", p.where},
                {"status", "pending"}};
  };
  if (PathExists(manifest)) {
    const Sweep s = LoadSweep(sweep_file);
    const json old = ReadJsonFile(manifest, "the sweep's manifest");
    const json& op = old.is_object() && old.contains("points") && old["points"].is_array()
                         ? old["points"]
                         : json::array();
    bool same = op.size() == s.points.size();
    for (size_t i = 0; same && i < s.points.size(); ++i)
      same = JsonTextOr(op[i], "name") == s.points[i].name &&
             JsonTextOr(op[i], "fingerprint") == s.points[i].fingerprint;
    if (!same)
      throw InputError(dir + ": holds another sweep (" + JsonTextOr(old, "sweep_file", "?") + ", " +
                       std::to_string(op.size()) + " points); give another -o or delete it");
    return s;  // the same sweep: nothing to do
  }
  if (!SweepDirEmpty(dir))
    throw InputError(dir + ": not empty and holds no sweep (sweep.json); give another -o");
  // Each point's resolved experiment is written as it is made (into points.partial/, renamed
  // to points/ when every point is valid), so no configuration is kept in memory.
  MakeDirectories(dir);
  const std::string abs_dir = fs::absolute(dir).lexically_normal().string();
  const std::string partial = dir + "/points.partial";
  std::error_code ec;
  fs::remove_all(partial, ec);  // left by an expansion that was killed (we hold the lock)
  MakeDirectories(partial);
  Sweep s;
  try {
    s = LoadSweep(sweep_file, [&](const SweepPoint& p, const ExperimentConfig& config) {
      json c = ToJson(config);
      c["output"]["dir"] = abs_dir + "/runs/" + p.name;
      WriteFileAtomic(partial + "/" + fs::path(SweepPointFile(p.index)).filename().string(),
                      "# stylecost sweep " + sweep_file + ", point " + std::to_string(p.index) +
                          " (the resolved experiment; JSON is YAML)\n" + c.dump(1) + "\n");
    });
  } catch (...) {
    fs::remove_all(partial, ec);
    throw;
  }
  fs::rename(partial, dir + "/points", ec);
  if (ec) throw InputError(dir + "/points: cannot move the expanded points there: " + ec.message());
  json points = json::array();
  for (const auto& p : s.points) points.push_back(entry(p));
  json m = {{"format", "stylecost.sweep"},
            {"version", 1},
            {"sweep_file", fs::absolute(s.file).lexically_normal().string()},
            {"base", fs::absolute(s.base).lexically_normal().string()},
            {"keys", s.keys},
            {"created", Iso8601Now()},
            {"points", std::move(points)}};
  m.update(SourceVersion());
  WriteFileAtomic(manifest, m.dump(1) + "\n");
  *created = true;
  return s;
}

}  // namespace stylecost
