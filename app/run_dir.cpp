#include "app/run_dir.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <sstream>

#include "geometry/errors.hpp"

namespace froth::cli {

namespace fs = std::filesystem;

namespace {

std::string numbered(const char* format, int64_t k) {
  char buf[48];
  std::snprintf(buf, sizeof buf, format, static_cast<long long>(k));
  return buf;
}

std::vector<std::string> split(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, sep)) out.push_back(cell);
  if (!line.empty() && line.back() == sep) out.emplace_back();
  return out;
}

// The first line of file (empty for an empty file) and the lines after it; false if the file
// cannot be opened.
bool read_file_lines(const fs::path& file, std::string& header, std::vector<std::string>& lines) {
  std::ifstream in(file);
  if (!in) return false;
  std::getline(in, header);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return true;
}

}  // namespace

std::string snapshot_name(int64_t index) { return numbered("s%04lld.h5", index); }
std::string sample_name(int64_t k) { return numbered("sample_%03lld", k); }
std::string sample_log(int64_t k) { return sample_name(k) + ".log"; }

std::string CsvSchema::header() const {
  std::string h;
  for (size_t i = 0; i < columns.size(); ++i) h += (i ? "," : "") + columns[i];
  return h;
}

const CsvSchema& SeriesCsv::schema() {
  static const CsvSchema s = [] {
    CsvSchema c{{"step", "t", "t_tilde", "bubbles", "mean_area", "energy_ratio", "mu2", "gas_total",
                 "area_error", "max_speed", "wall_s"}};
    for (const char* name : kCounterNames) c.columns.emplace_back(name);
    return c;
  }();
  return s;
}

const CsvSchema& EventsCsv::schema() {
  static const CsvSchema s{{"step", "t", "t_tilde", "kind", "sides", "sides_at_ell", "bubbles",
                            "areas", "macroscopic", "repair"}};
  return s;
}

const CsvSchema& StructureCsv::schema() {
  static const CsvSchema s{{"row", "step", "t_tilde", "n", "count", "p", "area_ratio", "aboav_m",
                            "dtheta", "dadt", "dndt", "dndt_von_neumann", "dndt_angle", "below_ell",
                            "ell2"}};
  return s;
}

std::string csv_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string CsvRow::text() const {
  std::string t;
  for (size_t i = 0; i < cells_.size(); ++i) {
    if (i) t += ',';
    t += cells_[i];
  }
  return t;
}

CsvTable CsvTable::read(const fs::path& file, bool required) {
  CsvTable t;
  t.file = file;
  std::string header;
  std::vector<std::string> lines;
  if (!read_file_lines(file, header, lines)) {
    if (required) throw InputError(file.string() + ": cannot read it");
    return t;
  }
  if (header.empty()) throw InputError(file.string() + ": empty");
  t.header = split(header, ',');
  for (const std::string& line : lines)
    if (!line.empty()) t.rows.push_back(split(line, ','));
  return t;
}

size_t CsvTable::find(const CsvSchema& schema, size_t column) const {
  const std::string& name = schema.columns.at(column);
  for (size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return i;
  throw InputError(file.string() + ": no column '" + name + "'");
}

double CsvTable::number(size_t r, size_t at) const {
  const std::vector<std::string>& row = rows.at(r);
  if (row.size() < header.size()) throw InputError(file.string() + ": a short row");
  const std::string& s = row[at];
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || *end != '\0') throw InputError(file.string() + ": '" + s + "' is not a number");
  return v;
}

std::vector<std::string> read_lines(const fs::path& file, const CsvSchema& schema, const std::string& what,
                                    bool required) {
  std::string header;
  std::vector<std::string> lines;
  if (!read_file_lines(file, header, lines)) {
    if (required) throw InputError(file.string() + ": cannot read the " + what);
    return lines;
  }
  if (header != schema.header()) throw InputError(file.string() + ": not a froth " + what);
  return lines;
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string run_status(const fs::path& dir) {
  const std::string s = read_text(dir / run_file::kSummary);
  const std::string key = "\"status\": \"";
  const size_t a = s.find(key);
  if (a == std::string::npos) return "";
  const size_t b = s.find('"', a + key.size());
  return b == std::string::npos ? "" : s.substr(a + key.size(), b - a - key.size());
}

double summary_number(const fs::path& dir, const std::string& key) {
  const std::string s = read_text(dir / run_file::kSummary);
  const std::string k = "\"" + key + "\": ";
  const size_t a = s.find(k);
  if (a == std::string::npos) return NAN;
  char* end = nullptr;
  const double v = std::strtod(s.c_str() + a + k.size(), &end);
  return end == s.c_str() + a + k.size() ? NAN : v;
}

}  // namespace froth::cli
