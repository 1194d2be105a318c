#include "liraco/io/lidar_pcd.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>

#include "liraco/util/input_error.hpp"

namespace liraco {
namespace {

struct PcdField {
  std::string name;
  int size = 4;
  char type = 'F';
  int count = 1;
  std::size_t offset = 0;  // in bytes within a binary record
};

struct PcdHeader {
  std::vector<PcdField> fields;
  std::size_t points = 0;
  std::string data;
  std::size_t data_start = 0;  // byte offset of the first point
  std::size_t record_bytes = 0;
};

std::vector<std::string> words_of(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> words;
  for (std::string word; in >> word;) words.push_back(word);
  return words;
}

std::size_t parse_count(const std::string& text, const std::string& name, const std::string& key) {
  std::size_t value = 0;
  try {
    std::size_t used = 0;
    value = std::stoul(text, &used);
    if (used != text.size()) throw std::invalid_argument(text);
  } catch (const std::exception&) {
    throw InputError(name, "PCD " + key + " '" + text + "' is not a whole number");
  }
  return value;
}

PcdHeader read_header(const std::vector<std::uint8_t>& bytes, const std::string& name) {
  PcdHeader header;
  std::size_t at = 0, width = 0, height = 1;
  bool have_points = false;
  std::vector<std::string> sizes, types, counts;
  while (header.data.empty()) {
    if (at >= bytes.size() || at > 65536)
      throw InputError(name, "PCD header has no DATA line (not a PCD file?)");
    std::size_t end = at;
    while (end < bytes.size() && bytes[end] != '\n') ++end;
    const std::string line(bytes.begin() + static_cast<std::ptrdiff_t>(at),
                           bytes.begin() + static_cast<std::ptrdiff_t>(end));
    at = end + 1;
    const std::vector<std::string> words = words_of(line);
    if (words.empty() || words[0][0] == '#') continue;
    const std::string& key = words[0];
    const std::vector<std::string> values(words.begin() + 1, words.end());
    if (key == "FIELDS") {
      for (const std::string& field : values) header.fields.push_back({field});
    } else if (key == "SIZE") {
      sizes = values;
    } else if (key == "TYPE") {
      types = values;
    } else if (key == "COUNT") {
      counts = values;
    } else if (key == "WIDTH" && values.size() == 1) {
      width = parse_count(values[0], name, key);
    } else if (key == "HEIGHT" && values.size() == 1) {
      height = parse_count(values[0], name, key);
    } else if (key == "POINTS" && values.size() == 1) {
      header.points = parse_count(values[0], name, key);
      have_points = true;
    } else if (key == "DATA" && values.size() == 1) {
      header.data = values[0];
    } else if (key != "VERSION" && key != "VIEWPOINT") {
      throw InputError(name, "PCD header line '" + line.substr(0, 40) + "' is not PCD (not a PCD file?)");
    }
  }
  header.data_start = std::min(at, bytes.size());  // a DATA line without its newline ends the file
  if (!have_points) header.points = width * height;
  const std::size_t n = header.fields.size();
  if (n == 0 || sizes.size() != n || types.size() != n || (!counts.empty() && counts.size() != n))
    throw InputError(name, "PCD header's FIELDS, SIZE, TYPE and COUNT do not agree in number");
  for (std::size_t f = 0; f < n; ++f) {
    PcdField& field = header.fields[f];
    field.size = static_cast<int>(parse_count(sizes[f], name, "SIZE"));
    field.type = types[f].size() == 1 ? types[f][0] : '?';
    field.count = counts.empty() ? 1 : static_cast<int>(parse_count(counts[f], name, "COUNT"));
    const bool known = (field.type == 'F' && (field.size == 4 || field.size == 8)) ||
                       ((field.type == 'U' || field.type == 'I') &&
                        (field.size == 1 || field.size == 2 || field.size == 4 || field.size == 8));
    if (!known || field.count < 1 || field.count > 1024)
      throw InputError(name, "PCD field " + field.name + " has type " + types[f] + " size " + sizes[f] +
                                 ": not a number type");
    field.offset = header.record_bytes;
    header.record_bytes += static_cast<std::size_t>(field.size) * static_cast<std::size_t>(field.count);
  }
  if (header.points == 0) throw InputError(name, "empty LiDAR scan (PCD with no points)");
  return header;
}

double binary_value(const std::uint8_t* p, const PcdField& field) {
  switch (field.type) {
    case 'F': {
      if (field.size == 4) {
        float v;
        std::memcpy(&v, p, 4);
        return v;
      }
      double v;
      std::memcpy(&v, p, 8);
      return v;
    }
    case 'U': {
      std::uint64_t v = 0;
      std::memcpy(&v, p, static_cast<std::size_t>(field.size));
      return static_cast<double>(v);
    }
    default: {
      std::int64_t v = 0;
      std::memcpy(&v, p, static_cast<std::size_t>(field.size));
      const int shift = 64 - 8 * field.size;
      return static_cast<double>((v << shift) >> shift);
    }
  }
}

int find_field(const PcdHeader& header, std::initializer_list<const char*> names) {
  for (std::size_t f = 0; f < header.fields.size(); ++f)
    for (const char* n : names)
      if (header.fields[f].name == n) return static_cast<int>(f);
  return -1;
}

// Drops a point with a NaN coordinate (a missing return); refuses one beyond float's range.
void add_point(LidarScan& scan, const double value[6], bool has_ring, bool has_time, const std::string& name) {
  if (std::isnan(value[0]) || std::isnan(value[1]) || std::isnan(value[2])) return;
  for (int f = 0; f < 6; ++f)
    if (!std::isfinite(static_cast<float>(value[f])) && (f < 3 || !std::isnan(value[f])))
      throw InputError(name, "PCD point " + std::to_string(scan.size()) + " has a value beyond a 32-bit float (corrupt?)");
  scan.x_m.push_back(static_cast<float>(value[0]));
  scan.y_m.push_back(static_cast<float>(value[1]));
  scan.z_m.push_back(static_cast<float>(value[2]));
  scan.intensity.push_back(std::isfinite(value[3]) ? static_cast<float>(value[3]) : 0.0f);
  if (has_ring) scan.ring.push_back(static_cast<std::uint16_t>(std::clamp(value[4], 0.0, 65535.0)));
  if (has_time) scan.point_time_s.push_back(static_cast<float>(value[5]));
}

}  // namespace

LidarScan decode_lidar_pcd(const std::vector<std::uint8_t>& bytes, const std::string& name) {
  const PcdHeader header = read_header(bytes, name);
  int wanted[6] = {find_field(header, {"x"}),    find_field(header, {"y"}),
                   find_field(header, {"z"}),    find_field(header, {"intensity", "i", "reflectivity"}),
                   find_field(header, {"ring"}), find_field(header, {"t", "time", "timestamp"})};
  for (int f = 0; f < 3; ++f)
    if (wanted[f] < 0) throw InputError(name, std::string("PCD has no field ") + "xyz"[f]);
  const bool has_ring = wanted[4] >= 0, has_time = wanted[5] >= 0;
  LidarScan scan;
  scan.source_path = name;
  double value[6];
  if (header.data == "binary") {
    const std::size_t needed = header.points * header.record_bytes;
    if (header.record_bytes == 0 || header.points > (bytes.size() - header.data_start) / header.record_bytes)
      throw InputError(name, "PCD binary data holds " + std::to_string(bytes.size() - header.data_start) +
                                 " bytes; " + std::to_string(header.points) + " points need " +
                                 std::to_string(needed) + " (truncated?)");
    for (std::size_t i = 0; i < header.points; ++i) {
      const std::uint8_t* record = bytes.data() + header.data_start + i * header.record_bytes;
      for (int f = 0; f < 6; ++f)
        value[f] = wanted[f] < 0
                       ? 0.0
                       : binary_value(record + header.fields[wanted[f]].offset, header.fields[wanted[f]]);
      add_point(scan, value, has_ring, has_time, name);
    }
  } else if (header.data == "ascii") {
    std::istringstream lines(
        std::string(bytes.begin() + static_cast<std::ptrdiff_t>(header.data_start), bytes.end()));
    std::size_t read = 0;
    for (std::string line; read < header.points && std::getline(lines, line);) {
      const std::vector<std::string> words = words_of(line);
      if (words.empty()) continue;
      // A field with COUNT > 1 spans several words: find where each wanted field starts.
      std::size_t expected = 0;
      for (const PcdField& field : header.fields) expected += static_cast<std::size_t>(field.count);
      if (words.size() != expected)
        throw InputError(name, "PCD point " + std::to_string(read) + " has " + std::to_string(words.size()) +
                                   " values, expected " + std::to_string(expected));
      for (int f = 0; f < 6; ++f) {
        value[f] = 0.0;
        if (wanted[f] < 0) continue;
        std::size_t word = 0;
        for (int g = 0; g < wanted[f]; ++g) word += static_cast<std::size_t>(header.fields[g].count);
        const std::string& text = words[word];
        char* end = nullptr;
        value[f] = std::strtod(text.c_str(), &end);
        if (end != text.c_str() + text.size())
          throw InputError(name, "PCD point " + std::to_string(read) + ": '" + text + "' is not a number");
      }
      add_point(scan, value, has_ring, has_time, name);
      ++read;
    }
    if (read < header.points)
      throw InputError(name, "PCD has " + std::to_string(read) + " of its " + std::to_string(header.points) +
                                 " points (truncated?)");
  } else {
    throw InputError(name, "PCD DATA " + header.data + " is not read (save it as ascii or binary)");
  }
  if (scan.empty()) throw InputError(name, "empty LiDAR scan (every PCD point is NaN)");
  return scan;
}

std::vector<std::uint8_t> encode_lidar_pcd(const LidarScan& scan, bool binary) {
  std::ostringstream out;
  out << "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z intensity\nSIZE 4 4 4 "
         "4\nTYPE F F F F\n"
      << "COUNT 1 1 1 1\nWIDTH " << scan.size() << "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS "
      << scan.size() << "\nDATA " << (binary ? "binary" : "ascii") << "\n";
  std::string text = out.str();
  std::vector<std::uint8_t> bytes(text.begin(), text.end());
  if (binary) {
    for (std::size_t i = 0; i < scan.size(); ++i) {
      const float point[4] = {scan.x_m[i], scan.y_m[i], scan.z_m[i], scan.intensity[i]};
      const auto* p = reinterpret_cast<const std::uint8_t*>(point);
      bytes.insert(bytes.end(), p, p + sizeof(point));
    }
  } else {
    std::ostringstream points;
    points.precision(9);
    for (std::size_t i = 0; i < scan.size(); ++i)
      points << scan.x_m[i] << ' ' << scan.y_m[i] << ' ' << scan.z_m[i] << ' ' << scan.intensity[i] << '\n';
    text = points.str();
    bytes.insert(bytes.end(), text.begin(), text.end());
  }
  return bytes;
}

}  // namespace liraco
