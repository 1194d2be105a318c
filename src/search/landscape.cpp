#include "liraco/search/landscape.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>

#include <type_traits>

#include "liraco/io/file_bytes.hpp"
#include "liraco/search/grid_reductions.hpp"
#include "liraco/io/hdf5_file.hpp"
#include "liraco/util/input_error.hpp"
#include "liraco/cost/cost_fingerprint.hpp"
#include "liraco/io/landscape_checkpoint.hpp"
#include "liraco/io/pending_output.hpp"

namespace liraco {
namespace {

const char* unit_of(int parameter) { return landscape_parameter_unit(parameter); }

double centre_of(const LandscapeSpec& spec, int parameter) {
  return parameter == kTimeOffsetParameter ? spec.centre_time_offset_ms : spec.centre[parameter];
}

double range_for(int parameter, double range_deg, double range_m, double range_ms) {
  return parameter == kTimeOffsetParameter ? range_ms : xi_param_is_angle(parameter) ? range_deg : range_m;
}

std::string describe(const LandscapeSpec& spec, const LandscapeMetadata& metadata) {
  std::ostringstream out;
  out.precision(17);
  out << format_xi(spec.centre, 12) << '|' << spec.mount.name;
  if (spec.centre_time_offset_ms != 0.0) out << "|dt=" << spec.centre_time_offset_ms;
  for (const auto& sweep : spec.sweeps) {
    out << '|' << sweep.group << '/' << sweep.name() << (sweep.keep_samples ? "" : "/reductions");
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
  if (sweep.keep_samples) {
    file.create_double_dataset(path + "/phi", dims);
    file.create_double_dataset(path + "/normalised", dims);
    file.create_double_dataset(path + "/objective", dims);
    file.create_int64_dataset(path + "/contained_points", dims);
  }
  file.set_attribute(path, "parameters", names);
  file.set_attribute(path, "units", units);
}

// Evaluates one row (the last axis) of a sweep; row is the flattened index of the other axes.
void evaluate_row(const ExtrinsicObjective& cost, const LandscapeSpec& spec, const LandscapeSweep& sweep, std::size_t row,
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

void store_row(SweepValues& values, std::size_t row, std::size_t row_length, const CheckpointRow& row_values) {
  const std::size_t begin = row * row_length;
  std::copy(row_values.phi.begin(), row_values.phi.end(), values.phi.begin() + static_cast<std::ptrdiff_t>(begin));
  std::copy(row_values.normalised.begin(), row_values.normalised.end(), values.normalised.begin() + static_cast<std::ptrdiff_t>(begin));
  std::copy(row_values.objective.begin(), row_values.objective.end(), values.objective.begin() + static_cast<std::ptrdiff_t>(begin));
  std::copy(row_values.contained_points.begin(), row_values.contained_points.end(),
            values.contained_points.begin() + static_cast<std::ptrdiff_t>(begin));
}

template <typename T>
std::vector<T> row_of(const std::vector<T>& values, std::size_t row, std::size_t row_length) {
  const auto begin = values.begin() + static_cast<std::ptrdiff_t>(row * row_length);
  return std::vector<T>(begin, begin + static_cast<std::ptrdiff_t>(row_length));
}

void write_matrix(Hdf5File& file, const std::string& name, std::size_t rows, std::size_t columns, const std::vector<double>& values) {
  file.create_double_dataset(name, {rows, columns});
  for (std::size_t r = 0; r < rows; ++r) file.write_double_row(name, r, row_of(values, r, columns));
}

void write_matrix(Hdf5File& file, const std::string& name, std::size_t rows, std::size_t columns,
                  const std::vector<std::int64_t>& values) {
  file.create_int64_dataset(name, {rows, columns});
  for (std::size_t r = 0; r < rows; ++r) file.write_int64_row(name, r, row_of(values, r, columns));
}

template <typename T>
void write_vector(Hdf5File& file, const std::string& name, const std::vector<T>& values) {
  if constexpr (std::is_same_v<T, double>) {
    file.create_double_dataset(name, {values.size()});
    file.write_double_row(name, 0, values);
  } else {
    file.create_int64_dataset(name, {values.size()});
    file.write_int64_row(name, 0, values);
  }
}

// A grid's reductions of its objective (search/grid_reductions.hpp) beside its samples.
void write_grid_reductions(Hdf5File& file, const LandscapeSpec& spec, const LandscapeSweep& sweep,
                           const std::vector<double>& objective_samples) {
  std::vector<std::size_t> shape;
  for (const LandscapeAxis& axis : sweep.axes) shape.push_back(axis.offsets.size());
  const GridReductions reductions = reduce_grid(shape, objective_samples);
  const std::string base = path_of(sweep);
  file.create_group(base + "/max_projection");
  for (const PairProjection& p : reductions.projections) {
    const std::string path = base + "/max_projection/" + landscape_parameter_name(sweep.axes[p.axis_a].parameter) + "__" +
                             landscape_parameter_name(sweep.axes[p.axis_b].parameter);
    file.create_group(path);
    write_matrix(file, path + "/objective", shape[p.axis_a], shape[p.axis_b], p.max_value);
    write_matrix(file, path + "/argmax", shape[p.axis_a], shape[p.axis_b], p.argmax);
    file.set_attribute(path, "axes", std::vector<double>{static_cast<double>(p.axis_a), static_cast<double>(p.axis_b)});
  }
  const std::string maxima = base + "/local_maxima";
  file.create_group(maxima);
  std::vector<std::int64_t> flat, basin;
  std::vector<double> objective, xi;
  for (const GridMaximum& m : reductions.maxima) {
    flat.push_back(m.flat);
    basin.push_back(m.basin_samples);
    objective.push_back(m.value);
    auto rest = static_cast<std::size_t>(m.flat);
    std::vector<double> point(shape.size());
    for (std::size_t a = shape.size(); a-- > 0;) {
      point[a] = centre_of(spec, sweep.axes[a].parameter) + sweep.axes[a].offsets[rest % shape[a]];
      rest /= shape[a];
    }
    xi.insert(xi.end(), point.begin(), point.end());
  }
  write_vector(file, maxima + "/flat_index", flat);
  write_vector(file, maxima + "/objective", objective);
  write_vector(file, maxima + "/basin_samples", basin);
  write_matrix(file, maxima + "/position", reductions.maxima.size(), shape.size(), xi);
  file.set_attribute(maxima, "count", static_cast<std::int64_t>(reductions.local_maxima));
  const std::string histogram = base + "/histogram";
  file.create_group(histogram);
  write_vector(file, histogram + "/edges", reductions.histogram_edges);
  write_vector(file, histogram + "/counts", reductions.histogram_counts);
}

bool has_reductions(const LandscapeSweep& sweep) { return sweep.group == "grids" && sweep.axes.size() >= 2; }

// Writes the final file afresh, in a fixed order, from the checkpoint's rows (read in order,
// one at a time) and the grids' objectives: an interrupted and an uninterrupted run give the
// same bytes, all but the values of /timing.
void write_final(Hdf5File& file, const LandscapeSpec& spec, const LandscapeMetadata& metadata,
                 LandscapeCheckpointReader& rows, const std::vector<std::vector<double>>& grid_objectives,
                 const LandscapeRunInfo& info) {
  write_root_attributes(file, spec, metadata);
  for (const std::string group : {"curves", "slices", "grids"}) file.create_group("/" + group);
  CheckpointRow values;
  for (std::size_t s = 0; s < spec.sweeps.size(); ++s) {
    const LandscapeSweep& sweep = spec.sweeps[s];
    create_sweep(file, sweep, spec);
    const std::string base = path_of(sweep);
    for (std::size_t row = 0; row < rows_of(sweep); ++row) {
      std::size_t read_sweep = 0, read_row = 0;
      if (!rows.next(read_sweep, read_row, values) || read_sweep != s || read_row != row)
        throw std::runtime_error("the landscape's checkpoint lost row " + std::to_string(row) + " of " + base);
      if (!sweep.keep_samples) continue;
      file.write_double_row(base + "/phi", row, values.phi);
      file.write_double_row(base + "/normalised", row, values.normalised);
      file.write_double_row(base + "/objective", row, values.objective);
      file.write_int64_row(base + "/contained_points", row, values.contained_points);
    }
    if (has_reductions(sweep)) write_grid_reductions(file, spec, sweep, grid_objectives[s]);
  }
  file.create_group("/timing");
  file.set_attribute("/timing", "seconds_last_run", info.seconds);
  file.set_attribute("/timing", "evaluations_last_run", static_cast<std::int64_t>(info.evaluations));
  file.set_attribute("/timing", "evaluations_per_second",
                     info.seconds > 0.0 ? static_cast<double>(info.evaluations) / info.seconds : 0.0);
}

// What the root keeps of each sweep while it runs: a grid's objective, for its reductions; the
// rest stays in the checkpoint until the final write.
std::vector<std::vector<double>> grid_objectives_of(const LandscapeSpec& spec) {
  std::vector<std::vector<double>> objectives(spec.sweeps.size());
  for (std::size_t s = 0; s < spec.sweeps.size(); ++s)
    if (has_reductions(spec.sweeps[s])) objectives[s].resize(spec.sweeps[s].samples());
  return objectives;
}

void keep_objective(std::vector<double>& grid_objective, std::size_t row, const CheckpointRow& values) {
  if (grid_objective.empty()) return;
  std::copy(values.objective.begin(), values.objective.end(),
            grid_objective.begin() + static_cast<std::ptrdiff_t>(row * values.objective.size()));
}

std::vector<SweepValues> empty_values(const LandscapeSpec& spec) {
  std::vector<SweepValues> values(spec.sweeps.size());
  for (std::size_t s = 0; s < spec.sweeps.size(); ++s) {
    const std::size_t samples = spec.sweeps[s].samples();
    values[s] = {std::vector<double>(samples), std::vector<double>(samples), std::vector<double>(samples),
                 std::vector<std::int64_t>(samples)};
  }
  return values;
}

void check_size(const LandscapeSpec& spec) {
  if (spec.sweeps.empty()) throw std::invalid_argument("the landscape has no curves, slices or grids");
  if (landscape_evaluations(spec) > kMaxLandscapeSamples)
    throw std::invalid_argument("a landscape of more than 2.5e8 samples does not fit in memory");
}

CheckpointShape checkpoint_shape(const ExtrinsicObjective& cost, const LandscapeSpec& spec, const LandscapeMetadata& metadata) {
  CheckpointShape shape;
  // The cost at the centre too: a dataset whose files changed between a kill and the rerun (the
  // same frame and point counts) is another run.
  shape.digest = checkpoint_digest(describe(spec, metadata) + "|cost=" +
                                   cost_fingerprint(cost, T_from_xi(spec.centre, spec.mount), spec.centre_time_offset_ms * 1e-3));
  for (const LandscapeSweep& sweep : spec.sweeps) {
    shape.rows_per_sweep.push_back(rows_of(sweep));
    shape.row_length.push_back(sweep.axes.back().offsets.size());
  }
  return shape;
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
  if (!(step > 0.0) || !(range >= 0.0) || !std::isfinite(range))
    throw std::invalid_argument("landscape ranges must be finite and >= 0, steps > 0");
  const double half = std::floor(range / step + 1e-9);
  if (!(2.0 * half + 1.0 <= static_cast<double>(kMaxAxisSamples)))
  {
    std::ostringstream message;
    message << "a landscape axis of range " << range << " in steps of " << step << " would have more than "
            << kMaxAxisSamples << " samples";
    throw std::invalid_argument(message.str());
  }
  const int whole_steps = static_cast<int>(half);
  std::vector<double> offsets;
  for (int k = -whole_steps; k <= whole_steps; ++k) offsets.push_back(k * step);
  return offsets;
}

std::vector<double> evenly_spaced_offsets(double range, int samples) {
  if (samples < 2 || samples > static_cast<int>(kMaxAxisSamples))
    throw std::invalid_argument("a slice or grid needs 2 to " + std::to_string(kMaxAxisSamples) + " steps per axis");
  if (!(range > 0.0) || !std::isfinite(range)) throw std::invalid_argument("slice and grid ranges must be finite and > 0");
  const double step = 2.0 * range / (samples - 1);
  const double middle = 0.5 * (samples - 1);  // an integer for odd counts: the centre is a sample
  std::vector<double> offsets;
  for (int k = 0; k < samples; ++k) offsets.push_back((k - middle) * step);
  return offsets;
}

void add_curves(LandscapeSpec& spec, const std::vector<int>& parameters, double range_deg, double step_deg,
                double range_m, double step_m, double range_ms, double step_ms) {
  for (int p : parameters)
    spec.sweeps.push_back({"curves", {{p, symmetric_offsets(range_for(p, range_deg, range_m, range_ms),
                                                            range_for(p, step_deg, step_m, step_ms))}}});
}

void add_slices(LandscapeSpec& spec, const std::vector<std::pair<int, int>>& pairs, double range_deg, double range_m,
                int steps, double range_ms) {
  for (const auto& [a, b] : pairs)
    spec.sweeps.push_back({"slices", {{a, evenly_spaced_offsets(range_for(a, range_deg, range_m, range_ms), steps)},
                                      {b, evenly_spaced_offsets(range_for(b, range_deg, range_m, range_ms), steps)}}});
}

void add_grid(LandscapeSpec& spec, const std::vector<int>& parameters, double range_deg, double range_m, int steps,
              double range_ms) {
  LandscapeSweep sweep{"grids", {}};
  for (int p : parameters) sweep.axes.push_back({p, evenly_spaced_offsets(range_for(p, range_deg, range_m, range_ms), steps)});
  if (!sweep.axes.empty()) spec.sweeps.push_back(sweep);
}

std::vector<int> parse_parameter_list(const std::string& text) {
  if (text == "all") return {0, 1, 2, 3, 4, 5};
  if (text.empty() || text == "none") return {};
  std::vector<int> out;
  std::stringstream stream(text);
  std::string name;
  while (std::getline(stream, name, ',')) {
    const int parameter = name == "time" || name == "dt" ? kTimeOffsetParameter : xi_param_from_name(name);
    if (parameter < 0) throw std::invalid_argument("unknown parameter '" + name + "' (roll pitch yaw x y z time)");
    out.push_back(parameter);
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

double landscape_evaluations(const LandscapeSpec& spec) {
  double total = 0.0;
  for (const LandscapeSweep& sweep : spec.sweeps) {
    double samples = 1.0;
    for (const LandscapeAxis& axis : sweep.axes) samples *= static_cast<double>(axis.offsets.size());
    total += samples;
  }
  return total;
}

std::vector<SweepValues> sample_landscape(const ExtrinsicObjective& cost, const LandscapeSpec& spec,
                                          const LandscapeProgress& progress) {
  check_size(spec);
  std::vector<SweepValues> values = empty_values(spec);
  std::size_t rows_total = 0, rows_done = 0;
  for (const LandscapeSweep& sweep : spec.sweeps) rows_total += rows_of(sweep);
  CheckpointRow row_values;
  for (std::size_t s = 0; s < spec.sweeps.size(); ++s)
    for (std::size_t row = 0; row < rows_of(spec.sweeps[s]); ++row) {
      evaluate_row(cost, spec, spec.sweeps[s], row, row_values.phi, row_values.normalised, row_values.objective,
                   row_values.contained_points);
      store_row(values[s], row, spec.sweeps[s].axes.back().offsets.size(), row_values);
      if (progress) progress(++rows_done, rows_total);
    }
  return values;
}

namespace {

// The rows of every sweep as one list (sweep by sweep, row by row: the checkpoint's order).
struct RowNumbering {
  std::vector<std::size_t> first_row_of_sweep;
  std::pair<std::size_t, std::size_t> sweep_and_row(std::size_t task) const {
    const auto next = std::upper_bound(first_row_of_sweep.begin(), first_row_of_sweep.end(), task);
    const auto s = static_cast<std::size_t>(next - first_row_of_sweep.begin()) - 1;
    return {s, task - first_row_of_sweep[s]};
  }
};

RowNumbering number_rows(const CheckpointShape& shape) {
  RowNumbering numbering;
  std::size_t total = 0;
  for (std::size_t rows : shape.rows_per_sweep) {
    numbering.first_row_of_sweep.push_back(total);
    total += rows;
  }
  return numbering;
}

// A row's values as one task result: phi, normalised, objective, then the contained points
// (exact as doubles below 2^53).
std::vector<double> pack_row(const CheckpointRow& row) {
  std::vector<double> packed(row.phi);
  packed.insert(packed.end(), row.normalised.begin(), row.normalised.end());
  packed.insert(packed.end(), row.objective.begin(), row.objective.end());
  for (std::int64_t n : row.contained_points) packed.push_back(static_cast<double>(n));
  return packed;
}

CheckpointRow unpack_row(const std::vector<double>& packed, std::size_t row_length) {
  if (packed.size() != 4 * row_length) throw std::runtime_error("a landscape row came back with the wrong length");
  const auto at = [&](std::size_t k) { return packed.begin() + static_cast<std::ptrdiff_t>(k * row_length); };
  CheckpointRow row;
  row.phi.assign(at(0), at(1));
  row.normalised.assign(at(1), at(2));
  row.objective.assign(at(2), at(3));
  for (auto it = at(3); it != at(4); ++it) row.contained_points.push_back(static_cast<std::int64_t>(*it));
  return row;
}

}  // namespace

LandscapeRunInfo run_landscape(const ExtrinsicObjective& cost, const LandscapeSpec& spec, const LandscapeMetadata& metadata,
                               const std::string& out_path, const LandscapeProgress& progress_callback,
                               std::size_t stop_after_rows, const TaskFarm& farm) {
  check_size(spec);
  const CheckpointShape shape = checkpoint_shape(cost, spec, metadata);
  const RowNumbering numbering = number_rows(shape);
  const TaskBody evaluate = [&](std::size_t task) {
    const auto [s, row] = numbering.sweep_and_row(task);
    CheckpointRow values;
    evaluate_row(cost, spec, spec.sweeps[s], row, values.phi, values.normalised, values.objective, values.contained_points);
    return pack_row(values);
  };
  LandscapeRunInfo info;
  if (!farm.is_root()) {
    farm.run({}, evaluate, {});
    return info;
  }
  check_output_writable(out_path);
  const auto start = std::chrono::steady_clock::now();
  std::vector<std::vector<double>> grid_objectives = grid_objectives_of(spec);
  LandscapeCheckpoint checkpoint(out_path + ".partial", shape, [&](std::size_t s, std::size_t row, CheckpointRow&& values) {
    keep_objective(grid_objectives[s], row, values);
  });
  std::vector<std::size_t> tasks;
  for (std::size_t s = 0; s < spec.sweeps.size(); ++s) {
    for (std::size_t row = checkpoint.rows_resumed()[s]; row < shape.rows_per_sweep[s]; ++row)
      tasks.push_back(numbering.first_row_of_sweep[s] + row);
    info.rows_total += shape.rows_per_sweep[s];
    info.rows_resumed += checkpoint.rows_resumed()[s];
  }
  const bool stopping_early = stop_after_rows > 0 && stop_after_rows < tasks.size();
  if (stopping_early) tasks.resize(stop_after_rows);
  // Rows may come back in any order; the checkpoint takes them in list order, so a run killed at
  // any moment resumes from whole rows.
  std::map<std::size_t, CheckpointRow> waiting;
  std::size_t next_to_checkpoint = 0, rows_done = info.rows_resumed;
  farm.run(tasks, evaluate, [&](std::size_t task, std::vector<double>&& packed) {
    const auto [s, row] = numbering.sweep_and_row(task);
    CheckpointRow row_values = unpack_row(packed, shape.row_length[s]);
    keep_objective(grid_objectives[s], row, row_values);
    info.evaluations += row_values.phi.size();
    waiting.emplace(task, std::move(row_values));
    for (auto it = waiting.begin(); it != waiting.end() && it->first == tasks[next_to_checkpoint]; it = waiting.erase(it)) {
      const auto [ready_sweep, ready_row] = numbering.sweep_and_row(it->first);
      checkpoint.append(ready_sweep, ready_row, it->second);
      ++next_to_checkpoint;
    }
    if (progress_callback) progress_callback(++rows_done, info.rows_total);
  });
  if (stopping_early) return info;
  info.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  PendingOutput output(out_path);
  {
    FileSource source(checkpoint.path());
    LandscapeCheckpointReader rows(source, shape);
    Hdf5File file = Hdf5File::create_output(output);
    write_final(file, spec, metadata, rows, grid_objectives, info);
  }
  output.commit();
  checkpoint.remove();
  return info;
}

}  // namespace liraco
