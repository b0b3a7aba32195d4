#include "core/file_util.h"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <vector>

#include "core/error.h"

namespace stylecost {

void WriteFileAtomic(const std::string& path, const std::string& content) {
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) throw InputError(path + ": cannot write: " + std::strerror(errno));
  const bool ok = std::fwrite(content.data(), 1, content.size(), f) == content.size() &&
                  std::fflush(f) == 0 && ::fsync(::fileno(f)) == 0;
  const bool closed = std::fclose(f) == 0;
  if (!ok || !closed) {
    std::remove(tmp.c_str());
    throw InputError(path + ": write failed: " + std::strerror(errno));
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string err = std::strerror(errno);
    std::remove(tmp.c_str());
    throw InputError(path + ": cannot rename the temporary file into place: " + err);
  }
}

bool PathExists(const std::filesystem::path& p) {
  std::error_code ec;
  return std::filesystem::exists(p, ec);
}
bool IsDirectory(const std::filesystem::path& p) {
  std::error_code ec;
  return std::filesystem::is_directory(p, ec);
}
bool IsRegularFile(const std::filesystem::path& p) {
  std::error_code ec;
  return std::filesystem::is_regular_file(p, ec);
}

void MakeDirectories(const std::filesystem::path& p) {
  std::error_code ec;
  std::filesystem::create_directories(p, ec);
  if (ec) throw InputError(p.string() + ": cannot create the directory: " + ec.message());
}

std::string ReadFile(const std::string& path) {
  if (IsDirectory(path)) throw InputError(path + ": is a directory; expected a file");
  std::error_code ec;
  const auto st = std::filesystem::status(path, ec);
  if (!ec && st.type() != std::filesystem::file_type::regular &&
      st.type() != std::filesystem::file_type::fifo)
    throw InputError(path + ": expected a regular file (this is a device or a socket)");
  if (!ec && st.type() == std::filesystem::file_type::regular) {
    const auto size = std::filesystem::file_size(path, ec);
    if (!ec && size > kMaxInputFileBytes)
      throw InputError(path + ": " + std::to_string(size) +
                       " bytes; input files may have at most " +
                       std::to_string(kMaxInputFileBytes >> 20) + " MiB");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int err = errno;
    throw InputError(path + (err == ENOENT
                                 ? ": file not found"
                                 : ": cannot open file: " + std::string(std::strerror(err))));
  }
  // Read in blocks up to the cap (a pipe has no size to check first).
  std::string out;
  char buf[1 << 16];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    out.append(buf, static_cast<size_t>(in.gcount()));
    if (out.size() > kMaxInputFileBytes)
      throw InputError(path + ": more than " + std::to_string(kMaxInputFileBytes >> 20) +
                       " MiB; input files may have at most that");
  }
  if (in.bad()) throw InputError(path + ": cannot read file: " + std::strerror(errno));
  return out;
}

namespace {

std::string LineColumn(const std::string& text, size_t pos) {
  const size_t line = 1 + std::count(text.begin(), text.begin() + pos, '\n');
  const size_t nl = pos == 0 ? std::string::npos : text.rfind('\n', pos - 1);
  const size_t column = pos - (nl == std::string::npos ? 0 : nl + 1) + 1;
  return "line " + std::to_string(line) + ", column " + std::to_string(column);
}

// One pass over the text before nlohmann parses it: nesting deeper than max_depth and a key
// repeated in an object (nlohmann keeps the last silently; YAML files refuse it too), each with
// its line and column. Syntax errors are left to the parser. Keys are compared as written.
std::string ScanJson(const std::string& text, int max_depth) {
  struct Level {
    bool object;
    std::set<std::string> keys;
  };
  std::vector<Level> stack;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '{' || c == '[') {
      if (static_cast<int>(stack.size()) >= max_depth)
        return "nested deeper than " + std::to_string(max_depth) + " levels at " +
               LineColumn(text, i);
      stack.push_back({c == '{', {}});
    } else if (c == '}' || c == ']') {
      if (!stack.empty()) stack.pop_back();
    } else if (c == '"') {
      const size_t start = i;
      for (++i; i < text.size() && text[i] != '"'; ++i)
        if (text[i] == '\\') ++i;
      if (i >= text.size()) return "";  // unterminated: the parser says so
      size_t k = i + 1;
      while (k < text.size() &&
             (text[k] == ' ' || text[k] == '\t' || text[k] == '\n' || text[k] == '\r'))
        ++k;
      if (k < text.size() && text[k] == ':' && !stack.empty() && stack.back().object) {
        const std::string key = text.substr(start + 1, i - start - 1);
        if (!stack.back().keys.insert(key).second)
          return "duplicate key '" + Excerpt(key) + "' at " + LineColumn(text, start) +
                 " (each key may appear once in an object)";
      }
    }
  }
  return "";
}

}  // namespace

std::optional<nlohmann::json> TryParseJson(const std::string& text, std::string* error,
                                           int max_depth) {
  using nlohmann::json;
  if (const std::string e = ScanJson(text, max_depth); !e.empty()) {
    if (error) *error = e;
    return std::nullopt;
  }
  try {
    return json::parse(text);
  } catch (const json::exception& e) {  // syntax errors, number overflow (1e999)
    if (error) {
      // The parser quotes what it last read, which can be the whole input: keep ~80 characters.
      std::string m = e.what();
      const size_t at = m.find("; last read: '");
      if (at != std::string::npos) {
        const size_t from = at + 14, to = m.rfind('\'');
        const std::string read = m.substr(from, to > from ? to - from : std::string::npos);
        m = m.substr(0, from) + Excerpt(read) + "'";
      }
      // A number overflow (out_of_range.406) has no position: find the number it quotes.
      const size_t q = m.find("number overflow parsing '");
      if (q != std::string::npos) {
        const size_t from = q + 25, to = m.find('\'', from);
        const size_t pos =
            to == std::string::npos ? std::string::npos : text.find(m.substr(from, to - from));
        if (pos != std::string::npos) {
          const size_t line = 1 + std::count(text.begin(), text.begin() + pos, '\n');
          const size_t nl = text.rfind('\n', pos);
          const size_t column = pos - (nl == std::string::npos ? 0 : nl + 1) + 1;
          m += " at line " + std::to_string(line) + ", column " + std::to_string(column);
        }
      }
      *error = Excerpt(m, 400);
    }
  }
  return std::nullopt;
}

nlohmann::json ParseJson(const std::string& text, const std::string& what) {
  std::string error;
  auto j = TryParseJson(text, &error);
  if (!j) throw InputError(what + ": not valid JSON: " + error);
  return std::move(*j);
}

nlohmann::json ReadJsonFile(const std::string& path, const std::string& hint) {
  const std::string text = ReadFile(path);
  std::string error;
  auto j = TryParseJson(text, &error);
  // The hint is for syntax errors (NaN written as NaN), not for depth or duplicate keys.
  const bool syntax = error.find("syntax error") != std::string::npos;
  if (!j)
    throw InputError(path + ": not valid JSON: " + error +
                     (hint.empty() || !syntax ? "" : " " + hint));
  return std::move(*j);
}

InputError JsonContextError(const std::string& path, const nlohmann::json::exception& e,
                            const std::string& hint) {
  // "[json.exception.type_error.302] type must be number, but is string": without
  // JSON_DIAGNOSTICS nlohmann names no field, so the message says "a field".
  std::string msg = e.what();
  if (msg.rfind("[json.exception.", 0) == 0 && msg.find("] ") != std::string::npos)
    msg = msg.substr(msg.find("] ") + 2);
  const auto replace = [&](const std::string& a, const std::string& b) {
    const size_t at = msg.find(a);
    if (at != std::string::npos) msg.replace(at, a.size(), b);
  };
  replace("type must be ", "expected a ");
  replace(", but is ", ", got a ");
  return InputError(path + ": a field: " + msg + (hint.empty() ? "" : " (" + hint + ")"));
}

std::string JsonTextOr(const nlohmann::json& j, const char* key, const std::string& def) {
  if (!j.is_object()) return def;
  const auto it = j.find(key);
  return it != j.end() && it->is_string() ? it->get<std::string>() : def;
}

long long JsonIntOr(const nlohmann::json& j, const char* key, long long def) {
  if (!j.is_object()) return def;
  const auto it = j.find(key);
  return it != j.end() && it->is_number_integer() ? it->get<long long>() : def;
}

}  // namespace stylecost
