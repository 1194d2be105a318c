#include "liraco/io/lidar_text.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>

#include "liraco/util/input_error.hpp"

namespace liraco {
namespace {

std::vector<std::string> split_fields(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  for (char c : line) {
    if (c == ',' || c == ' ' || c == '\t' || c == '\r' || c == ';') {
      if (!field.empty()) fields.push_back(field);
      field.clear();
    } else {
      field += c;
    }
  }
  if (!field.empty()) fields.push_back(field);
  return fields;
}

bool parse_double(const std::string& text, double& value) {
  const char* end = text.data() + text.size();
  const auto [at, error] = std::from_chars(text.data(), end, value);
  return error == std::errc() && at == end;
}

bool all_numbers(const std::vector<std::string>& fields) {
  double value = 0.0;
  for (const std::string& field : fields)
    if (!parse_double(field, value)) return false;
  return true;
}

// Column index of x, y, z, intensity, ring (-1: absent).
struct Columns {
  int index[5] = {0, 1, 2, 3, 4};
  int count = 0;
};

Columns columns_from_header(const std::vector<std::string>& header, const std::string& name) {
  Columns columns;
  for (int& index : columns.index) index = -1;
  const char* names[5][2] = {{"x", "x"}, {"y", "y"}, {"z", "z"}, {"intensity", "i"}, {"ring", "ring"}};
  for (int c = 0; c < static_cast<int>(header.size()); ++c)
    for (int f = 0; f < 5; ++f)
      if (header[c] == names[f][0] || header[c] == names[f][1]) columns.index[f] = c;
  for (int f = 0; f < 3; ++f)
    if (columns.index[f] < 0)
      throw InputError(name, "line 1: the header names no column " + std::string(names[f][0]));
  columns.count = static_cast<int>(header.size());
  return columns;
}

}  // namespace

LidarScan parse_lidar_text(const std::string& text, const std::string& name) {
  LidarScan scan;
  scan.source_path = name;
  std::istringstream lines(text);
  std::string line;
  std::size_t line_number = 0;
  Columns columns;
  bool first = true;
  while (std::getline(lines, line)) {
    ++line_number;
    const std::vector<std::string> fields = split_fields(line);
    if (fields.empty()) continue;
    if (first) {
      first = false;
      if (!all_numbers(fields)) {
        columns = columns_from_header(fields, name);
        continue;
      }
      if (fields.size() < 3)
        throw InputError(name, "line 1: expected x,y,z[,intensity[,ring]], found " +
                                   std::to_string(fields.size()) + " field(s)");
      columns.count = static_cast<int>(std::min<std::size_t>(fields.size(), 5));
      for (int f = columns.count; f < 5; ++f) columns.index[f] = -1;
    }
    const std::string where = "line " + std::to_string(line_number);
    if (static_cast<int>(fields.size()) < columns.count)
      throw InputError(name, where + ": " + std::to_string(fields.size()) + " field(s), expected " +
                                 std::to_string(columns.count));
    double value[5] = {0.0, 0.0, 0.0, 0.0, 0.0};
    for (int f = 0; f < 5; ++f) {
      if (columns.index[f] < 0) continue;
      if (!parse_double(fields[columns.index[f]], value[f]) || !std::isfinite(static_cast<float>(value[f])))
        throw InputError(name, where + ": '" + printable_excerpt(fields[columns.index[f]], 40) + "' is not a finite 32-bit number");
    }
    scan.x_m.push_back(static_cast<float>(value[0]));
    scan.y_m.push_back(static_cast<float>(value[1]));
    scan.z_m.push_back(static_cast<float>(value[2]));
    scan.intensity.push_back(static_cast<float>(value[3]));
    if (columns.index[4] >= 0) {
      if (!(value[4] >= 0.0 && value[4] < 65536.0))
        throw InputError(name, where + ": ring " + fields[columns.index[4]] + " is not a ring number");
      scan.ring.push_back(static_cast<std::uint16_t>(value[4]));
    }
  }
  if (scan.empty()) throw InputError(name, "empty LiDAR scan (no point lines)");
  return scan;
}

std::string format_lidar_text(const LidarScan& scan) {
  std::ostringstream out;
  out.precision(9);
  for (std::size_t i = 0; i < scan.size(); ++i)
    out << scan.x_m[i] << ',' << scan.y_m[i] << ',' << scan.z_m[i] << ',' << scan.intensity[i] << ','
        << (scan.ring.empty() ? 0 : scan.ring[i]) << '\n';
  return out.str();
}

}  // namespace liraco
