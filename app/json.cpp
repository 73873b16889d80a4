#include "app/json.hpp"

#include <fstream>
#include <sstream>

#include "geometry/errors.hpp"
#include "geometry/io/atomic_file.hpp"

namespace froth::cli {

std::string json_text(const Json& j, int indent) {
  return j.dump(indent, ' ', /*ensure_ascii=*/false, Json::error_handler_t::replace);
}

void write_json(const std::filesystem::path& path, const Json& j) {
  write_text_atomically(path.string(), json_text(j) + "\n");
}

Json read_json(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot read it");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(path.string() + ": cannot read it");
  try {
    return Json::parse(text.str());
  } catch (const Json::parse_error& e) {
    throw InputError(path.string() + ": not JSON (" + e.what() + ")");
  }
}

}  // namespace froth::cli
