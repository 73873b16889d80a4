// JSON for the files froth writes and reads back (summary.json, ensemble.json, analysis.json)
// and for validate --json: nlohmann::json, its keys kept in the order they were set.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

namespace froth::cli {

using Json = nlohmann::ordered_json;

// j as text: with indent >= 0 one key or element a line, indented that much a level, else all on
// one line. NaN and infinities become null (JSON has neither); bytes that are not UTF-8 (a file
// name, a message) become U+FFFD.
std::string json_text(const Json& j, int indent = 2);

// Writes json_text(j) and a newline to path atomically (atomic_file.hpp).
void write_json(const std::filesystem::path& path, const Json& j);

// The JSON of the file at path; InputError naming the file if it cannot be read or is not JSON.
Json read_json(const std::filesystem::path& path);

}  // namespace froth::cli
