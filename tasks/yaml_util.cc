#include "tasks/yaml_util.h"

#include <cmath>
#include <filesystem>
#include <set>

#include "core/error.h"
#include "core/file_util.h"

namespace stylecost {

YamlReader::YamlReader(const std::string& path) : path_(path) {
  if (!PathExists(path)) throw InputError(path + ": file not found");
  if (IsDirectory(path)) throw InputError(path + ": is a directory; expected a YAML file");
  const std::string text = ReadFile(path);  // regular files only, size-capped
  try {
    root_ = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw InputError(path + ":" + std::to_string(e.mark.line + 1) +
                     ": YAML syntax error: " + e.msg);
  } catch (const YAML::BadFile&) {
    throw InputError(path + ": cannot open file");
  } catch (const std::ios_base::failure& e) {
    throw InputError(path + ": cannot read file: " + e.what());
  }
  CheckKeys(root_, nullptr, 0);
}

YamlReader::YamlReader(std::string path, YAML::Node root)
    : path_(std::move(path)), root_(std::move(root)) {
  CheckKeys(root_, nullptr, 0);
}

namespace {

// Where CheckKeys is, as a chain to the root: the "styles[0].name" text is made only for a
// message (making it for every value cost more than the check itself on large documents).
struct YamlPath {
  const YamlPath* parent;
  const std::string* key;  // a mapping's key, or null for a list's entry
  size_t index;
};

std::string PathText(const YamlPath* p) {
  if (!p) return "";
  const std::string up = PathText(p->parent);
  if (!p->key) return up + "[" + std::to_string(p->index) + "]";
  const std::string k = p->key->empty() ? "\"\"" : Excerpt(*p->key);
  return up.empty() ? k : up + "." + k;
}

}  // namespace

void YamlReader::CheckKeys(const YAML::Node& n, const void* where, int depth) const {
  const YamlPath* at = static_cast<const YamlPath*>(where);
  const auto name = [&](const char* root) {
    const std::string t = PathText(at);
    return t.empty() ? std::string(root) : t;
  };
  // Every value is visited once per path to it, so aliases (*a) count each time they are used:
  // a 1 KB "alias bomb" of 10^9 values stops here instead of in every later walk.
  if (++visited_ > kMaxYamlValues)
    Fail(n, name("document"),
         "the document expands to more than " + std::to_string(kMaxYamlValues) +
             " values (aliases *name count each time they are used); stylecost files need "
             "far fewer");
  if (depth > 64)
    Fail(n, name("document"),
         "nested deeper than 64 levels (lists and mappings inside each other)");
  if (n.IsSequence()) {
    size_t i = 0;
    for (auto it = n.begin(); it != n.end(); ++it, ++i) {
      const YamlPath child{at, nullptr, i};
      CheckKeys(*it, &child, depth + 1);
    }
  } else if (n.IsMap()) {
    std::set<std::string> seen;
    for (const auto& kv : n) {
      if (!kv.first.IsScalar())
        Fail(kv.first, name("key"),
             std::string("a key must be text, got a ") +
                 (kv.first.IsSequence() ? "list"
                  : kv.first.IsMap()    ? "mapping"
                                        : "null") +
                 " (write the key itself, e.g. seed: 1)");
      const YamlPath child{at, &kv.first.Scalar(), 0};
      if (!seen.insert(kv.first.Scalar()).second)
        Fail(kv.first, PathText(&child), "duplicate key (each key may appear once in a mapping)");
      CheckKeys(kv.second, &child, depth + 1);
    }
  }
}

void YamlReader::Fail(const YAML::Node& node, const std::string& key,
                      const std::string& message) const {
  const int line = node.IsDefined() && node.Mark().line >= 0 ? node.Mark().line + 1 : 1;
  // An empty key is the document itself (its top-level mapping).
  throw InputError(path_ + ":" + std::to_string(line) + ": " + (key.empty() ? "(document)" : key) +
                   ": " + message);
}

void YamlReader::ExpectMap(const YAML::Node& node, const std::string& key,
                           std::initializer_list<const char*> allowed) const {
  if (!node.IsMap()) Fail(node, key, "expected a mapping");
  for (const auto& kv : node) {
    const std::string k = kv.first.IsScalar() ? kv.first.Scalar() : "?";
    bool ok = false;
    for (const char* a : allowed) ok |= k == a;
    if (!ok) {
      std::string list;
      for (const char* a : allowed) list += std::string(list.empty() ? "" : ", ") + a;
      Fail(kv.first, key.empty() ? Excerpt(k) : key + "." + Excerpt(k),
           "unknown key (expected one of: " + list + ")");
    }
  }
}

YAML::Node YamlReader::Required(const YAML::Node& map, const std::string& parent,
                                const char* key) const {
  const YAML::Node n = map[key];
  if (!n.IsDefined())
    Fail(map, parent.empty() ? key : parent + "." + key, "required key is missing");
  return n;
}

std::string YamlReader::String(const YAML::Node& node, const std::string& key) const {
  if (!node.IsScalar()) Fail(node, key, "expected a string");
  return node.as<std::string>();
}

double YamlReader::Number(const YAML::Node& node, const std::string& key) const {
  if (!node.IsScalar()) Fail(node, key, "expected a number");
  double v;
  try {
    v = node.as<double>();
  } catch (const YAML::Exception&) {
    Fail(node, key, "expected a number, got '" + Excerpt(node.Scalar()) + "'");
  }
  if (!std::isfinite(v)) Fail(node, key, "expected a finite number");
  return v;
}

int YamlReader::Integer(const YAML::Node& node, const std::string& key) const {
  if (!node.IsScalar()) Fail(node, key, "expected an integer");
  try {
    return node.as<int>();
  } catch (const YAML::Exception&) {
    Fail(node, key, "expected an integer, got '" + Excerpt(node.Scalar()) + "'");
  }
}

Eigen::VectorXd YamlReader::Vector(const YAML::Node& node, const std::string& key, int size) const {
  if (!node.IsSequence())
    Fail(node, key,
         size >= 0 ? "expected a list of " + std::to_string(size) + " numbers"
                   : "expected a list of numbers");
  if (size >= 0 && static_cast<int>(node.size()) != size)
    Fail(node, key,
         "expected " + std::to_string(size) + " numbers, got " + std::to_string(node.size()));
  Eigen::VectorXd v(node.size());
  for (size_t i = 0; i < node.size(); ++i)
    v[i] = Number(node[i], key + "[" + std::to_string(i) + "]");
  return v;
}

}  // namespace stylecost
