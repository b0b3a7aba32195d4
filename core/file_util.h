// Writing output files without leaving half-written data: write a temporary file beside the
// target, then rename it over the target (atomic on POSIX file systems).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace stylecost {

// Throws InputError naming the path when the file cannot be written.
void WriteFileAtomic(const std::string& path, const std::string& content);
// Throws InputError naming the path when it cannot be read.
std::string ReadFile(const std::string& path);
// Reads and parses a JSON file. Throws InputError naming the path (and `hint`, appended to the
// parser's message) when it cannot be read or is not valid JSON.
nlohmann::json ReadJsonFile(const std::string& path, const std::string& hint = "");

}  // namespace stylecost
