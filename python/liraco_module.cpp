// The Python module `liraco`: datasets, the objective, calibrate, landscapes and trials, over
// the same library calls the CLI makes (so the numbers are the CLI's to the last digit).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <stdexcept>

#include "liraco/util/input_error.hpp"
#include "liraco/pipeline/frame_selection.hpp"
#include "liraco/pipeline/calibrate_dataset.hpp"
#include "liraco/pipeline/model_variants.hpp"
#include "liraco/pipeline/calibration_record.hpp"
#include "liraco/pipeline/trials.hpp"
#include "liraco/search/landscape.hpp"

namespace py = pybind11;
using namespace liraco;

namespace {

struct PyDataset {
  Dataset dataset;
};

struct PyObjective {
  std::shared_ptr<const Dataset> dataset;
  MountRotation mount;
  EngineSettings engine;
  std::shared_ptr<const CostFunction> cost;
};

DatasetOptions dataset_options(const py::kwargs& options) {
  DatasetOptions out;
  for (const auto& [key, value] : options) {
    const std::string name = py::str(key);
    if (name == "pairing") out.pairing = pairing_from_name(value.cast<std::string>());
    else if (name == "frames") out.max_frames = value.cast<int>();
    else if (name == "first_frame") out.first_frame = value.cast<int>();
    else if (name == "stationary_only") out.stationary_only = value.cast<bool>();
    else if (name == "frame_stride") out.frame_stride = value.cast<int>();
    else if (name == "select_frames") out.select_frames = value.cast<int>();
    else if (name == "drop_unpaired") out.drop_unpaired = value.cast<bool>();
    else if (name == "stream_frames") out.defer_frames = value.cast<bool>();
    else if (name == "lidar_stamp") out.lidar_stamp = spin_stamp_from_name(value.cast<std::string>());
    else if (name == "layout") out.layout_file = value.cast<std::string>();
    else if (name == "calib") out.calib_file = value.cast<std::string>();
    else throw std::invalid_argument("load_dataset: unknown option '" + name + "'");
  }
  if (out.first_frame < 0 || out.max_frames < 0 || out.select_frames < 0)
    throw std::invalid_argument("load_dataset: frames must not be negative");
  if (out.frame_stride < 1) throw std::invalid_argument("load_dataset: frame_stride must be at least 1");
  // Scored under the default thresholds (the cost's own are not known when the data is read).
  if (out.select_frames > 0) out.frame_score = structure_frame_score(OccupancyOptions{});
  return out;
}

// The engine options every evaluating call takes (names as the CLI's, underscores for dashes).
bool take_engine_option(EngineSettings& engine, const std::string& name, const py::handle& value) {
  if (name == "objective") engine.cost.objective = objective_from_name(value.cast<std::string>());
  else if (name == "restrainer") engine.cost.restrainer = restrainer_from_name(value.cast<std::string>());
  else if (name == "index") engine.prepare.index = index_kind_from_name(value.cast<std::string>());
  else if (name == "motion_compensation") engine.motion_compensation = motion_compensation_from_name(value.cast<std::string>());
  else if (name == "threads") engine.cost.num_threads = value.cast<int>();
  else if (name == "lidar_time_offset_ms") engine.cost.lidar_time_offset_s = value.cast<double>() * 1e-3;
  else if (name == "v_th") engine.prepare.occupancy.v_threshold = value.cast<double>();
  else if (name == "w_th") engine.prepare.occupancy.w_threshold = value.cast<double>();
  else if (name == "ground_removal") engine.prepare.lidar.ground.enabled = value.cast<bool>();
  else if (name == "max_range") engine.prepare.occupancy.max_range_m = value.cast<double>();
  else if (name == "min_range") engine.prepare.occupancy.min_range_m = value.cast<double>();
  else if (name == "vertical_beamwidth") engine.prepare.occupancy.vertical_beamwidth_deg = value.cast<double>();
  else if (name == "horizontal_beamwidth") engine.prepare.occupancy.horizontal_beamwidth_deg = value.cast<double>();
  else if (name == "beam_density_weighting") engine.prepare.lidar.beam_density_weighting = value.cast<bool>();
  else if (name == "coverage_saturation") engine.cost.coverage.saturation_weight = value.cast<double>();
  else if (name == "false_alarm_weight") engine.cost.coverage.false_alarm_weight = value.cast<double>();
  else return false;
  return true;
}

// A 4x4 array (T_radar_lidar) or six numbers (xi: roll, pitch, yaw [deg], x, y, z [m]).
Eigen::Isometry3d transform_of(const py::object& value, const MountRotation& mount) {
  const py::array_t<double, py::array::c_style | py::array::forcecast> array = py::array_t<double>::ensure(value);
  if (!array) throw std::invalid_argument("expected a 4x4 array or six numbers");
  if (array.ndim() == 2 && array.shape(0) == 4 && array.shape(1) == 4) {
    Eigen::Matrix4d M;
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) M(r, c) = array.at(r, c);
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.matrix() = M;
    return T;
  }
  if (array.ndim() == 1 && array.shape(0) == 6) {
    Xi xi;
    for (int i = 0; i < 6; ++i) xi[i] = array.at(i);
    return T_from_xi(xi, mount);
  }
  throw std::invalid_argument("expected a 4x4 array or six numbers (xi)");
}

// Six numbers are taken as they are (no round trip through the 4x4); a 4x4 gives its xi.
Xi xi_of(const py::object& value, const MountRotation& mount) {
  const py::array_t<double, py::array::c_style | py::array::forcecast> array = py::array_t<double>::ensure(value);
  if (array && array.ndim() == 1 && array.shape(0) == 6) {
    Xi xi;
    for (int i = 0; i < 6; ++i) xi[i] = array.at(i);
    return xi;
  }
  return xi_from_T(transform_of(value, mount), mount);
}

py::dict cost_dict(const CostValue& value, const CostOptions& options) {
  py::dict out;
  out["phi"] = value.phi;
  out["normalised"] = value.normalised();
  out["objective"] = value.objective(options);
  out["contained_points"] = value.contained_points;
  out["band_points"] = value.band_points;
  out["band_weight"] = value.band_weight;
  return out;
}

py::object json_to_python(const nlohmann::json& value) { return py::module_::import("json").attr("loads")(value.dump()); }

template <typename T>
py::array_t<T> array_of(const std::vector<T>& values, const std::vector<py::ssize_t>& shape) {
  py::array_t<T> out(shape);
  std::copy(values.begin(), values.end(), out.mutable_data());
  return out;
}

py::array_t<double> xi_rows(const std::vector<Xi>& rows) {
  py::array_t<double> out({static_cast<py::ssize_t>(rows.size()), py::ssize_t{6}});
  for (std::size_t r = 0; r < rows.size(); ++r)
    for (int k = 0; k < 6; ++k) out.mutable_at(static_cast<py::ssize_t>(r), k) = rows[r][k];
  return out;
}

PipelineSettings pipeline_settings(const py::kwargs& settings, EngineSettings& engine) {
  PipelineSettings out;
  for (const auto& [key, value] : settings) {
    const std::string name = py::str(key);
    if (take_engine_option(engine, name, value)) continue;
    if (name == "lock") out.calibration.locked = parse_locked_parameters(value.cast<std::string>());
    else if (name == "starts") out.calibration.random_starts = value.cast<int>();
    else if (name == "max_evals") out.calibration.max_evaluations = value.cast<int>();
    else if (name == "seed") out.calibration.seed = value.cast<std::uint64_t>();
    else if (name == "algorithm") out.calibration.algorithm = value.cast<std::string>();
    else if (name == "bound_deg") out.calibration.bound_deg = value.cast<double>();
    else if (name == "bound_m") out.calibration.bound_m = value.cast<double>();
    else if (name == "profile") out.profile = value.cast<bool>();
    else if (name == "model_spread") out.model_spread = value.cast<bool>();
    else if (name == "refine_heights") out.refine_heights = value.cast<bool>();
    else if (name == "prior") out.prior = parse_prior(value.cast<std::string>());
    else if (name == "global_search") out.global = value.cast<bool>();
    else if (name == "estimate_range_offset") out.range_offset_grid = value.cast<std::string>();
    else if (name == "estimate_time_offset") out.time_offset_grid = value.cast<std::string>();
    else throw std::invalid_argument("calibrate: unknown setting '" + name + "'");
  }
  return out;
}

py::dict landscape_dict(const LandscapeSpec& spec, const std::vector<SweepValues>& values) {
  py::dict out;
  for (std::size_t s = 0; s < spec.sweeps.size(); ++s) {
    const LandscapeSweep& sweep = spec.sweeps[s];
    std::vector<py::ssize_t> shape;
    py::list axes;
    for (const LandscapeAxis& axis : sweep.axes) {
      shape.push_back(static_cast<py::ssize_t>(axis.offsets.size()));
      std::vector<double> absolute;
      const double centre = axis.parameter == kTimeOffsetParameter ? spec.centre_time_offset_ms : spec.centre[axis.parameter];
      for (double offset : axis.offsets) absolute.push_back(centre + offset);
      axes.append(array_of(absolute, {static_cast<py::ssize_t>(absolute.size())}));
    }
    py::dict entry;
    entry["axes"] = axes;
    entry["phi"] = array_of(values[s].phi, shape);
    entry["normalised"] = array_of(values[s].normalised, shape);
    entry["objective"] = array_of(values[s].objective, shape);
    entry["contained_points"] = array_of(values[s].contained_points, shape);
    out[py::str(sweep.group + "/" + sweep.name())] = entry;
  }
  return out;
}

}  // namespace

PYBIND11_MODULE(liraco, m) {
  m.doc() = "liraco: targetless LiDAR / 360-degree radar extrinsic calibration (the library behind the liraco CLI).";
  m.attr("__version__") = LIRACO_VERSION;
  py::register_exception<InputError>(m, "InputError", PyExc_ValueError);

  py::class_<PyDataset, std::shared_ptr<PyDataset>>(m, "Dataset", "A dataset read in its own layout (ORR, Boreas, RADIATE, MulRan, polar images or described).")
      .def_property_readonly("root", [](const PyDataset& d) { return d.dataset.root; })
      .def_property_readonly("frames", [](const PyDataset& d) { return d.dataset.frames.size(); })
      .def_property_readonly("mount", [](const PyDataset& d) { return d.dataset.mount.name; })
      .def_property_readonly(
          "truth_xi",
          [](const PyDataset& d) -> py::object {
            if (!d.dataset.T_radar_lidar_truth) return py::none();
            const Xi xi = xi_from_T(*d.dataset.T_radar_lidar_truth, d.dataset.mount);
            return py::cast(std::vector<double>(xi.begin(), xi.end()));
          },
          "the ground truth as xi (roll, pitch, yaw [deg], x, y, z [m] around the mount), or None");

  m.def(
      "load_dataset",
      [](const std::string& path, const py::kwargs& options) {
        return std::make_shared<PyDataset>(PyDataset{load_dataset(path, dataset_options(options))});
      },
      py::arg("path"),
      "load_dataset(path, pairing='nearest', frames=0, first_frame=0, stationary_only=False, frame_stride=1,\n"
      "             select_frames=0 (this many chosen by radar structure, one per equal stretch), drop_unpaired=False,\n"
      "             stream_frames=False (frames held without pixels and points, read while prepared),\n"
      "             lidar_stamp='middle', layout='radiate' or 'rig.yaml', calib='default-calib.yaml') -> Dataset. Raises liraco.InputError naming the file on bad input.");

  py::class_<PyObjective>(m, "Objective",
                          "The cost of one dataset, prepared once: call it on a 4x4 T_radar_lidar or an xi for the "
                          "objective the searches maximise; evaluate() for every part of it.")
      .def(py::init([](const std::shared_ptr<PyDataset>& dataset, const py::kwargs& options) {
             PyObjective out;
             out.dataset = std::shared_ptr<const Dataset>(dataset, &dataset->dataset);
             out.mount = dataset->dataset.mount;
             for (const auto& [key, value] : options)
               if (!take_engine_option(out.engine, py::str(key), value))
                 throw std::invalid_argument("Objective: unknown option '" + std::string(py::str(key)) + "'");
             out.cost = std::make_shared<const CostFunction>(build_cost_function(dataset->dataset, out.engine));
             return out;
           }),
           py::arg("dataset"),
           "Objective(dataset, objective='phi', restrainer='parabolic', index='auto', motion_compensation='auto',\n"
           "          threads=0, lidar_time_offset_ms=0, v_th=..., w_th=..., ground_removal=True,\n"
           "          min_range=(the dataset's), max_range=100 [m] (the radar cells scored),\n"
           "          vertical_beamwidth=1.8, horizontal_beamwidth=0.9 [deg], beam_density_weighting=False,\n"
           "          coverage_saturation=0.3, false_alarm_weight=1.0)")
      .def("__call__", [](const PyObjective& o, const py::object& x) { return o.cost->objective(transform_of(x, o.mount)); },
           py::arg("T_or_xi"), "the objective's value at a 4x4 T_radar_lidar or an xi")
      .def("evaluate", [](const PyObjective& o, const py::object& x) {
             return cost_dict(o.cost->evaluate(transform_of(x, o.mount)), o.cost->options());
           },
           py::arg("T_or_xi"), "phi, normalised, objective, contained_points, band_points, band_weight")
      .def_property_readonly("frames", [](const PyObjective& o) { return o.cost->frames().size(); })
      .def_property_readonly("lidar_points", [](const PyObjective& o) { return o.cost->point_count(); })
      .def_property_readonly("index", [](const PyObjective& o) { return std::string(o.cost->frames().front().index_name()); });

  m.def(
      "calibrate",
      [](const std::shared_ptr<PyDataset>& dataset, const py::object& init, const py::kwargs& settings) {
        EngineSettings engine;
        const PipelineSettings pipeline = pipeline_settings(settings, engine);
        const MountRotation& mount = dataset->dataset.mount;
        const Xi initial = xi_of(init, mount);  // reads a Python object: before the GIL is released
        DatasetCalibration result = [&] {
          py::gil_scoped_release release;
          return calibrate_dataset(dataset->dataset, engine, mount, initial, pipeline);
        }();
        const nlohmann::json reading = {{"engine", {{"motion_compensation", result.engine.prepare.motion.compensate}}}};
        return json_to_python(calibration_record(dataset->dataset, mount, result, pipeline, "python", reading));
      },
      py::arg("dataset"), py::arg("init"),
      "calibrate(dataset, init, lock='', starts=4, max_evals=1500, seed=1, algorithm='bobyqa', bound_deg=10,\n"
      "          bound_m=2, profile=True, model_spread=True, prior='', global_search=False, estimate_range_offset='',\n"
      "          estimate_time_offset='', refine_heights=True,\n"
      "          objective=..., restrainer=..., index=..., motion_compensation=..., threads=...) -> dict\n"
      "The pipeline `liraco calibrate` runs; the dict holds what calibration.json holds.");

  m.def(
      "landscape",
      [](const PyObjective& objective, const py::object& centre, const std::string& curves, double curve_range_deg,
         double curve_step_deg, double curve_range_m, double curve_step_m, const std::string& slices, double slice_range_deg,
         double slice_range_m, int slice_steps, const std::string& grid, double grid_range_deg, double grid_range_m,
         int grid_steps) {
        LandscapeSpec spec;
        spec.mount = objective.mount;
        spec.centre = xi_of(centre, objective.mount);
        spec.centre_time_offset_ms = objective.engine.cost.lidar_time_offset_s * 1e3;
        add_curves(spec, parse_parameter_list(curves), curve_range_deg, curve_step_deg, curve_range_m, curve_step_m);
        add_slices(spec, parse_parameter_pairs(slices), slice_range_deg, slice_range_m, slice_steps);
        add_grid(spec, parse_parameter_list(grid), grid_range_deg, grid_range_m, grid_steps);
        std::vector<SweepValues> values;
        {
          py::gil_scoped_release release;
          values = sample_landscape(*objective.cost, spec);
        }
        return landscape_dict(spec, values);
      },
      py::arg("objective"), py::arg("centre"), py::arg("curves") = "all", py::arg("curve_range_deg") = 5.0,
      py::arg("curve_step_deg") = 0.1, py::arg("curve_range_m") = 2.0, py::arg("curve_step_m") = 0.05,
      py::arg("slices") = "none", py::arg("slice_range_deg") = 5.0, py::arg("slice_range_m") = 1.0,
      py::arg("slice_steps") = 41, py::arg("grid") = "none", py::arg("grid_range_deg") = 2.0, py::arg("grid_range_m") = 0.5,
      py::arg("grid_steps") = 9,
      "The cost around a centre: {'curves/yaw_deg': {'axes': [array], 'phi': array, 'normalised': ..., 'objective': ...,\n"
      "'contained_points': ...}, 'slices/yaw_deg__tx_m': ..., 'grids/...': ...}, the arrays liraco landscape writes.");

  m.def(
      "trials",
      [](const PyObjective& objective, const py::object& reference, int trials, double spread_deg, double spread_m,
         std::uint64_t seed, const std::string& lock, int starts, int max_evals, bool profile, bool model_spread,
         bool refine_heights) {
        TrialsOptions options;
        options.trials = trials;
        options.spread_deg = spread_deg;
        options.spread_m = spread_m;
        options.seed = seed;
        options.profile = profile;
        options.calibration.locked = parse_locked_parameters(lock);
        options.calibration.random_starts = starts;
        options.calibration.max_evaluations = max_evals;
        options.calibration.bound_deg = std::max(options.calibration.bound_deg, 2.0 * spread_deg);
        options.calibration.bound_m = std::max(options.calibration.bound_m, 2.0 * spread_m);
        if (trials < 1) throw std::invalid_argument("trials must be at least 1");
        const Xi xi = xi_of(reference, objective.mount);
        const ModelVariants variants = model_variants_of(*objective.dataset, objective.engine);
        if (model_spread) options.model_variants = &variants;
        std::optional<EchoCorrelation> echo;
        if (refine_heights)
          echo = echo_objective_of(*objective.dataset, objective.engine, options.calibration.locked);
        options.echo_objective = echo ? &*echo : nullptr;
        TrialsResult r;
        {
          py::gil_scoped_release release;
          r = run_trials(*objective.cost, objective.mount, xi, options);
        }
        py::dict out;
        out["start_xi"] = xi_rows(r.starts);
        out["end_xi"] = xi_rows(r.ends);
        out["truth_xi"] = xi_rows(r.truths);
        out["reported_sigma"] = xi_rows(r.reported_sigma);
        out["search_end_xi"] = xi_rows(r.search_ends);
        out["search_sigma"] = xi_rows(r.search_sigma);
        out["objective_start"] = array_of(r.objective_start, {static_cast<py::ssize_t>(r.objective_start.size())});
        out["objective_end"] = array_of(r.objective_end, {static_cast<py::ssize_t>(r.objective_end.size())});
        out["trial_seed"] = array_of(r.seeds, {static_cast<py::ssize_t>(r.seeds.size())});
        out["success"] = py::cast(std::vector<bool>(r.success.begin(), r.success.end()));
        out["mean_error"] = py::cast(std::vector<double>(r.mean_error.begin(), r.mean_error.end()));
        out["std_error"] = py::cast(std::vector<double>(r.std_error.begin(), r.std_error.end()));
        return out;
      },
      py::arg("objective"), py::arg("reference"), py::arg("trials") = 10, py::arg("spread_deg") = 5.0,
      py::arg("spread_m") = 1.0, py::arg("seed") = 1, py::arg("lock") = "", py::arg("starts") = 4,
      py::arg("max_evals") = 1500, py::arg("profile") = true, py::arg("model_spread") = true,
      py::arg("refine_heights") = true,
      "Seeded random guesses around `reference`, each calibrated as liraco calibrate would (model_spread: the\n"
      "alternative sensor models in each sigma, as calibrate has them; refine_heights: roll, pitch and t_z on\n"
      "the echo objective, as calibrate does): dict of numpy arrays.");
}
