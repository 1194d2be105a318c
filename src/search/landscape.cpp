#include "liraco/search/landscape.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "liraco/io/file_bytes.hpp"
#include "liraco/io/hdf5_file.hpp"
#include "liraco/io/input_error.hpp"

namespace liraco {
namespace {

const char* unit_of(int parameter) { return landscape_parameter_unit(parameter); }

double centre_of(const LandscapeSpec& spec, int parameter) {
  return parameter == kTimeOffsetParameter ? spec.centre_time_offset_ms : spec.centre[parameter];
}

double range_for(int parameter, double range_deg, double range_m, double range_ms) {
  return parameter == kTimeOffsetParameter ? range_ms : xi_param_is_angle(parameter) ? range_deg : range_m;
}

std::uint64_t fnv1a(const std::string& text) {
  std::uint64_t hash = 1469598103934665603ULL;
  for (unsigned char c : text) hash = (hash ^ c) * 1099511628211ULL;
  return hash;
}

std::string describe(const LandscapeSpec& spec, const LandscapeMetadata& metadata) {
  std::ostringstream out;
  out.precision(17);
  out << format_xi(spec.centre, 12) << '|' << spec.mount.name;
  if (spec.centre_time_offset_ms != 0.0) out << "|dt=" << spec.centre_time_offset_ms;
  for (const auto& sweep : spec.sweeps) {
    out << '|' << sweep.group << '/' << sweep.name();
    for (const auto& axis : sweep.axes)
      for (double v : axis.offsets) out << ',' << v;
  }
  for (const auto& [key, value] : metadata.text) out << '|' << key << '=' << value;
  for (const auto& [key, value] : metadata.numbers) out << '|' << key << '=' << value;
  return out.str();
}

std::size_t rows_of(const LandscapeSweep& sweep) { return sweep.samples() / sweep.axes.back().offsets.size(); }

std::string path_of(const LandscapeSweep& sweep) { return "/" + sweep.group + "/" + sweep.name(); }

void write_root_attributes(Hdf5File& file, const LandscapeSpec& spec, const LandscapeMetadata& metadata) {
  file.set_attribute("/", "centre_xi", std::vector<double>(spec.centre.begin(), spec.centre.end()));
  file.set_attribute("/", "centre_time_offset_ms", spec.centre_time_offset_ms);
  file.set_attribute("/", "parameter_names", std::vector<std::string>(kXiNames.begin(), kXiNames.end()));
  file.set_attribute("/", "mount", spec.mount.name);
  file.set_attribute("/", "convention", std::string(
      "p_radar = R p_lidar + t; R = R_mount * Rz(yaw_deg) Ry(pitch_deg) Rx(roll_deg); t in radar axes"));
  for (const auto& [key, value] : metadata.text) file.set_attribute("/", key, value);
  for (const auto& [key, value] : metadata.numbers) file.set_attribute("/", key, value);
}

void create_sweep(Hdf5File& file, const LandscapeSweep& sweep, const LandscapeSpec& spec) {
  const std::string path = path_of(sweep);
  file.create_group(path);
  std::vector<hsize_t> dims;
  std::vector<std::string> names, units;
  for (std::size_t a = 0; a < sweep.axes.size(); ++a) {
    const LandscapeAxis& axis = sweep.axes[a];
    dims.push_back(axis.offsets.size());
    names.push_back(landscape_parameter_name(axis.parameter));
    units.push_back(unit_of(axis.parameter));
    std::vector<double> values;
    for (double offset : axis.offsets) values.push_back(centre_of(spec, axis.parameter) + offset);
    const std::string axis_name = path + "/axis" + std::to_string(a);
    file.create_double_dataset(axis_name, {axis.offsets.size()});
    file.write_double_row(axis_name, 0, values);
    file.set_attribute(axis_name, "parameter", std::string(landscape_parameter_name(axis.parameter)));
    file.set_attribute(axis_name, "unit", std::string(unit_of(axis.parameter)));
    file.set_attribute(axis_name, "centre", centre_of(spec, axis.parameter));
  }
  file.create_double_dataset(path + "/phi", dims);
  file.create_double_dataset(path + "/normalised", dims);
  file.create_double_dataset(path + "/objective", dims);
  file.create_int64_dataset(path + "/contained_points", dims);
  file.set_attribute(path, "parameters", names);
  file.set_attribute(path, "units", units);
}

// Evaluates one row (the last axis) of a sweep; row is the flattened index of the other axes.
void evaluate_row(const CostFunction& cost, const LandscapeSpec& spec, const LandscapeSweep& sweep, std::size_t row,
                  std::vector<double>& phi, std::vector<double>& normalised, std::vector<double>& objective,
                  std::vector<std::int64_t>& contained) {
  std::array<double, 7> point{};  // xi, then the time offset [ms]
  std::copy(spec.centre.begin(), spec.centre.end(), point.begin());
  point[kTimeOffsetParameter] = spec.centre_time_offset_ms;
  std::size_t rest = row;
  for (int a = static_cast<int>(sweep.axes.size()) - 2; a >= 0; --a) {
    const LandscapeAxis& axis = sweep.axes[a];
    point[axis.parameter] = centre_of(spec, axis.parameter) + axis.offsets[rest % axis.offsets.size()];
    rest /= axis.offsets.size();
  }
  const LandscapeAxis& last = sweep.axes.back();
  phi.clear();
  normalised.clear();
  objective.clear();
  contained.clear();
  for (double offset : last.offsets) {
    point[last.parameter] = centre_of(spec, last.parameter) + offset;
    Xi xi;
    std::copy(point.begin(), point.begin() + 6, xi.begin());
    const CostValue value = cost.evaluate_at(T_from_xi(xi, spec.mount), point[kTimeOffsetParameter] * 1e-3);
    phi.push_back(value.phi);
    normalised.push_back(value.normalised());
    objective.push_back(value.objective(cost.options()));
    contained.push_back(value.contained_points);
  }
}

struct Progress {
  std::uint64_t digest = 0;
  std::map<std::string, std::size_t> rows_done;
};

Progress read_progress(const std::string& path) {
  Progress progress;
  try {
    const nlohmann::json object = nlohmann::json::parse(read_file_text(path));
    progress.digest = object.at("digest").get<std::uint64_t>();
    for (const auto& [name, rows] : object.at("rows_done").items()) progress.rows_done[name] = rows.get<std::size_t>();
  } catch (const std::exception&) {
    progress = {};
  }
  return progress;
}

void write_progress(const std::string& path, const Progress& progress) {
  nlohmann::json object;
  object["digest"] = progress.digest;
  object["rows_done"] = progress.rows_done;
  write_file_atomically(path, object.dump() + "\n");
}

// Opens the partial file of an interrupted run with the same arguments, or starts afresh.
Hdf5File open_or_create(const std::string& partial, const std::string& progress_path, const LandscapeSpec& spec,
                        const LandscapeMetadata& metadata, Progress& progress) {
  const std::uint64_t digest = fnv1a(describe(spec, metadata));
  progress = read_progress(progress_path);
  if (progress.digest == digest && std::filesystem::exists(partial)) {
    try {
      return Hdf5File::open_read_write(partial);
    } catch (const InputError&) {  // a kill mid-write can leave it unreadable: start over
    }
  }
  progress = {};
  progress.digest = digest;
  Hdf5File file = Hdf5File::create(partial);
  write_root_attributes(file, spec, metadata);
  for (const std::string group : {"curves", "slices", "grids"}) file.create_group("/" + group);
  for (const LandscapeSweep& sweep : spec.sweeps) {
    create_sweep(file, sweep, spec);
    progress.rows_done[path_of(sweep)] = 0;
  }
  file.flush();
  write_progress(progress_path, progress);
  return file;
}

// Writes the final file afresh, in a fixed order, from the checkpointed partial file: an
// interrupted and an uninterrupted run then give the same bytes (HDF5's own allocation in a
// reopened file would differ), all but the values of /timing.
void write_final(const std::string& path, const Hdf5File& partial, const LandscapeSpec& spec,
                 const LandscapeMetadata& metadata, const LandscapeRunInfo& info) {
  Hdf5File file = Hdf5File::create(path);
  write_root_attributes(file, spec, metadata);
  for (const std::string group : {"curves", "slices", "grids"}) file.create_group("/" + group);
  for (const LandscapeSweep& sweep : spec.sweeps) {
    create_sweep(file, sweep, spec);
    const std::string base = path_of(sweep);
    const std::size_t row_length = sweep.axes.back().offsets.size();
    const std::vector<double> phi = partial.read_doubles(base + "/phi");
    const std::vector<double> normalised = partial.read_doubles(base + "/normalised");
    const std::vector<double> objective = partial.read_doubles(base + "/objective");
    const std::vector<double> contained = partial.read_doubles(base + "/contained_points");
    for (std::size_t row = 0; row < rows_of(sweep); ++row) {
      const auto begin = static_cast<std::ptrdiff_t>(row * row_length), end = begin + static_cast<std::ptrdiff_t>(row_length);
      file.write_double_row(base + "/phi", row, std::vector<double>(phi.begin() + begin, phi.begin() + end));
      file.write_double_row(base + "/normalised", row, std::vector<double>(normalised.begin() + begin, normalised.begin() + end));
      file.write_double_row(base + "/objective", row, std::vector<double>(objective.begin() + begin, objective.begin() + end));
      std::vector<std::int64_t> counts;
      for (auto it = contained.begin() + begin; it != contained.begin() + end; ++it) counts.push_back(static_cast<std::int64_t>(*it));
      file.write_int64_row(base + "/contained_points", row, counts);
    }
  }
  file.create_group("/timing");
  file.set_attribute("/timing", "seconds_last_run", info.seconds);
  file.set_attribute("/timing", "evaluations_last_run", static_cast<std::int64_t>(info.evaluations));
  file.set_attribute("/timing", "evaluations_per_second",
                     info.seconds > 0.0 ? static_cast<double>(info.evaluations) / info.seconds : 0.0);
}

}  // namespace

const char* landscape_parameter_name(int parameter) {
  return parameter == kTimeOffsetParameter ? "time_offset_ms" : kXiNames.at(static_cast<std::size_t>(parameter));
}

const char* landscape_parameter_unit(int parameter) {
  return parameter == kTimeOffsetParameter ? "ms" : xi_param_is_angle(parameter) ? "deg" : "m";
}

std::string LandscapeSweep::name() const {
  std::string out;
  for (const auto& axis : axes) out += (out.empty() ? "" : "__") + std::string(landscape_parameter_name(axis.parameter));
  return out;
}

std::size_t LandscapeSweep::samples() const {
  std::size_t n = 1;
  for (const auto& axis : axes) n *= axis.offsets.size();
  return n;
}

std::vector<double> symmetric_offsets(double range, double step) {
  if (!(step > 0.0) || !(range >= 0.0)) throw std::invalid_argument("landscape ranges must be >= 0 and steps > 0");
  const int half = static_cast<int>(std::floor(range / step + 1e-9));
  std::vector<double> offsets;
  for (int k = -half; k <= half; ++k) offsets.push_back(k * step);
  return offsets;
}

void add_curves(LandscapeSpec& spec, const std::vector<int>& parameters, double range_deg, double step_deg,
                double range_m, double step_m, double range_ms, double step_ms) {
  for (int p : parameters)
    spec.sweeps.push_back({"curves", {{p, symmetric_offsets(range_for(p, range_deg, range_m, range_ms),
                                                            range_for(p, step_deg, step_m, step_ms))}}});
}

namespace {
std::vector<double> steps_over(double range, int steps) {
  if (steps < 2) throw std::invalid_argument("a slice or grid needs at least 2 steps per axis");
  return symmetric_offsets(range, 2.0 * range / (steps - 1));
}
}  // namespace

void add_slices(LandscapeSpec& spec, const std::vector<std::pair<int, int>>& pairs, double range_deg, double range_m,
                int steps, double range_ms) {
  for (const auto& [a, b] : pairs)
    spec.sweeps.push_back({"slices", {{a, steps_over(range_for(a, range_deg, range_m, range_ms), steps)},
                                      {b, steps_over(range_for(b, range_deg, range_m, range_ms), steps)}}});
}

void add_grid(LandscapeSpec& spec, const std::vector<int>& parameters, double range_deg, double range_m, int steps,
              double range_ms) {
  LandscapeSweep sweep{"grids", {}};
  for (int p : parameters) sweep.axes.push_back({p, steps_over(range_for(p, range_deg, range_m, range_ms), steps)});
  if (!sweep.axes.empty()) spec.sweeps.push_back(sweep);
}

std::vector<int> parse_parameter_list(const std::string& text) {
  if (text == "all") return {0, 1, 2, 3, 4, 5};
  if (text.empty() || text == "none") return {};
  const std::map<std::string, int> names = {{"roll", 0}, {"pitch", 1}, {"yaw", 2}, {"x", 3},  {"y", 4},  {"z", 5},
                                            {"tx", 3},   {"ty", 4},    {"tz", 5},  {"rx", 0}, {"ry", 1}, {"rz", 2},
                                            {"time", kTimeOffsetParameter}, {"dt", kTimeOffsetParameter}};
  std::vector<int> out;
  std::stringstream stream(text);
  std::string name;
  while (std::getline(stream, name, ',')) {
    const auto it = names.find(name);
    if (it == names.end()) throw std::invalid_argument("unknown parameter '" + name + "' (roll pitch yaw x y z time)");
    out.push_back(it->second);
  }
  return out;
}

std::vector<std::pair<int, int>> parse_parameter_pairs(const std::string& text) {
  std::vector<std::pair<int, int>> pairs;
  if (text.empty() || text == "none") return pairs;
  if (text == "all") {
    for (int a = 0; a < 6; ++a)
      for (int b = a + 1; b < 6; ++b) pairs.push_back({a, b});
    return pairs;
  }
  std::stringstream stream(text);
  std::string pair;
  while (std::getline(stream, pair, ',')) {
    const auto colon = pair.find(':');
    if (colon == std::string::npos) throw std::invalid_argument("slice '" + pair + "' must be name:name");
    const auto a = parse_parameter_list(pair.substr(0, colon)), b = parse_parameter_list(pair.substr(colon + 1));
    if (a.size() != 1 || b.size() != 1 || a[0] == b[0]) throw std::invalid_argument("slice '" + pair + "' must name two parameters");
    pairs.push_back({a[0], b[0]});
  }
  return pairs;
}

LandscapeRunInfo run_landscape(const CostFunction& cost, const LandscapeSpec& spec, const LandscapeMetadata& metadata,
                               const std::string& out_path, const LandscapeProgress& progress_callback,
                               std::size_t stop_after_rows) {
  if (spec.sweeps.empty()) throw std::invalid_argument("the landscape has no curves, slices or grids");
  const std::string partial = out_path + ".partial", progress_path = out_path + ".progress";
  const auto start = std::chrono::steady_clock::now();
  Progress progress;
  Hdf5File file = open_or_create(partial, progress_path, spec, metadata, progress);
  LandscapeRunInfo info;
  for (const auto& sweep : spec.sweeps) {
    info.rows_total += rows_of(sweep);
    info.rows_resumed += progress.rows_done[path_of(sweep)];
  }
  std::size_t rows_done = info.rows_resumed, rows_this_run = 0;
  std::vector<double> phi, normalised, objective;
  std::vector<std::int64_t> contained;
  for (const LandscapeSweep& sweep : spec.sweeps) {
    const std::string path = path_of(sweep);
    for (std::size_t row = progress.rows_done[path]; row < rows_of(sweep); ++row) {
      if (stop_after_rows > 0 && rows_this_run >= stop_after_rows) return info;
      evaluate_row(cost, spec, sweep, row, phi, normalised, objective, contained);
      file.write_double_row(path + "/phi", row, phi);
      file.write_double_row(path + "/normalised", row, normalised);
      file.write_double_row(path + "/objective", row, objective);
      file.write_int64_row(path + "/contained_points", row, contained);
      file.flush();
      progress.rows_done[path] = row + 1;
      write_progress(progress_path, progress);
      info.evaluations += phi.size();
      ++rows_this_run;
      if (progress_callback) progress_callback(++rows_done, info.rows_total);
    }
  }
  info.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const std::string finishing = out_path + ".finishing";
  write_final(finishing, file, spec, metadata, info);
  file.close();
  std::error_code error;
  std::filesystem::rename(finishing, out_path, error);
  if (error) throw InputError(out_path, "cannot rename the finished landscape into place: " + error.message());
  std::filesystem::remove(partial, error);
  std::filesystem::remove(progress_path, error);
  return info;
}

}  // namespace liraco
