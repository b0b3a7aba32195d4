// Writing output files without leaving half-written data: write a temporary file beside the
// target, then rename it over the target (atomic on POSIX file systems).
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "core/error.h"

namespace stylecost {

// std::filesystem's exists / is_directory / is_regular_file without exceptions: false also when
// the path cannot be examined (a name too long, no permission). For paths from user input,
// where the throwing versions turned bad input into "internal error".
bool PathExists(const std::filesystem::path& p);
bool IsDirectory(const std::filesystem::path& p);
bool IsRegularFile(const std::filesystem::path& p);

// std::filesystem::create_directories, throwing InputError "PATH: cannot create the directory:
// REASON" (not a directory on the way, read-only, name too long) instead of filesystem_error.
void MakeDirectories(const std::filesystem::path& p);

// Throws InputError naming the path when the file cannot be written.
void WriteFileAtomic(const std::string& path, const std::string& content);
// Input files (trajectories, costs, worlds, YAML) have at most this many bytes.
constexpr size_t kMaxInputFileBytes = size_t{256} << 20;
// Throws InputError naming the path when it cannot be read, is a device or a socket (/dev/zero
// would be read until memory runs out), or is larger than kMaxInputFileBytes.
std::string ReadFile(const std::string& path);
// Reads and parses a JSON file. Throws InputError naming the path (and `hint`, appended to the
// parser's message) when it cannot be read or is not valid JSON (ParseJson's rules).
nlohmann::json ReadJsonFile(const std::string& path, const std::string& hint = "");

// JSON input nests at most this deep (objects and arrays): deeper documents are refused at
// parse time, before the recursive copies and comparisons of nlohmann::json can overflow the
// stack (a document nested 100,000 deep did).
constexpr int kMaxJsonDepth = 64;
// Parses JSON text; nullopt with *error set ("syntax error at byte 12: ...", "number overflow
// ...", "nested deeper than 64 levels") when it is not valid or too deep.
std::optional<nlohmann::json> TryParseJson(const std::string& text, std::string* error,
                                           int max_depth = kMaxJsonDepth);
// The same; throws InputError "what: not valid JSON: ..." instead.
nlohmann::json ParseJson(const std::string& text, const std::string& what);

// j[key] when j is an object holding text (or an integer) there, else `def`: for the files the
// program writes for itself and reads tolerantly (status, summaries), where an edited or cut
// field counts as missing.
std::string JsonTextOr(const nlohmann::json& j, const char* key, const std::string& def = "");
long long JsonIntOr(const nlohmann::json& j, const char* key, long long def = 0);

// A JSON type or lookup error met while reading a file (one that was hand-edited or damaged) as
// an InputError "PATH: a field: expected a string, got a number (HINT)". Readers check the fields
// they know first (naming them); this is the net under them. (nlohmann's JSON_DIAGNOSTICS would
// name the field too, at a parent pointer per value and a flood of GCC 12 -Warray-bounds
// false positives; not set.)
InputError JsonContextError(const std::string& path, const nlohmann::json::exception& e,
                            const std::string& hint = "");
// Runs read() and turns nlohmann's exceptions into JsonContextError(path, ..., hint).
template <class F>
auto ReadingJson(const std::string& path, const std::string& hint, F read) -> decltype(read()) {
  try {
    return read();
  } catch (const nlohmann::json::exception& e) {
    throw JsonContextError(path, e, hint);
  }
}

}  // namespace stylecost
