// liraco landscape DATASET --center ...: cost curves, slices and grids into HDF5.
#include <iostream>
#include <sstream>
#include <nlohmann/json.hpp>

#include "dataset_cli.hpp"
#include "engine_cli.hpp"
#include "liraco/app/commands.hpp"
#include "liraco/search/landscape.hpp"
#include "landscape_metadata.hpp"
#include "liraco/io/pending_output.hpp"
#include "processes.hpp"
#include "progress.hpp"
#include "report_format.hpp"
#include "work_budget.hpp"
#include "xi_source.hpp"

namespace liraco::app {
namespace {

struct LandscapeCli {
  DatasetCli dataset;
  EngineCli engine;
  std::string centre = "truth";
  std::string mount;
  std::string out = "landscape.h5";
  std::string curves = "all";
  double curve_range_deg = kPaperCurveRangeDeg, curve_step_deg = kPaperCurveStepDeg;
  double curve_range_m = kPaperCurveRangeM, curve_step_m = kPaperCurveStepM;
  double curve_range_ms = 50.0, curve_step_ms = 2.5;
  std::string slices = "none";
  double slice_range_deg = 5.0, slice_range_m = 1.0;
  int slice_steps = 41;
  std::string grid = "none";
  double grid_range_deg = 2.0, grid_range_m = 0.5;
  int grid_steps = 9;
  bool grid_samples = true;
  WorkBudget budget;
};

}  // namespace

CommandRunner add_landscape_command(CLI::App& app) {
  auto cli = std::make_shared<LandscapeCli>();
  CLI::App* command = app.add_subcommand("landscape", "map the cost around a centre into HDF5 (curves, slices, grids)");
  cli->dataset.add_to(*command);
  cli->dataset.add_streaming_to(*command);
  cli->engine.add_to(*command);
  command->add_option("--center,--centre", cli->centre, "truth, a result/extrinsic FILE, FILE:initial, or xi")->capture_default_str();
  command->add_option("--mount", cli->mount, "nominal mount rotation (default: the dataset's)");
  command->add_option("--out", cli->out, "HDF5 file to write")->capture_default_str();
  command->add_option("--curves", cli->curves, "1-D curves: all, none or a list (roll,pitch,yaw,x,y,z)")->capture_default_str();
  command->add_option("--curve-range-deg", cli->curve_range_deg)->capture_default_str();
  command->add_option("--curve-step-deg", cli->curve_step_deg)->capture_default_str();
  command->add_option("--curve-range-m", cli->curve_range_m)->capture_default_str();
  command->add_option("--curve-step-m", cli->curve_step_m)->capture_default_str();
  command->add_option("--curve-range-ms", cli->curve_range_ms, "time offset curve (the 'time' parameter): +- this [ms]")->capture_default_str();
  command->add_option("--curve-step-ms", cli->curve_step_ms)->capture_default_str();
  command->add_option("--slices", cli->slices, "2-D slices: all (15 pairs), none, or roll:pitch,yaw:x")->capture_default_str();
  command->add_option("--slice-range-deg", cli->slice_range_deg)->capture_default_str();
  command->add_option("--slice-range-m", cli->slice_range_m)->capture_default_str();
  command->add_option("--slice-steps", cli->slice_steps, "samples per slice axis")->capture_default_str();
  command->add_option("--grid", cli->grid, "N-D grid over these parameters (e.g. yaw,x,y)")->capture_default_str();
  command->add_option("--grid-range-deg", cli->grid_range_deg)->capture_default_str();
  command->add_option("--grid-range-m", cli->grid_range_m)->capture_default_str();
  command->add_option("--grid-steps", cli->grid_steps, "samples per grid axis")->capture_default_str();
  command->add_flag("!--no-grid-samples", cli->grid_samples,
                    "the file holds the grid's axes and reductions (max-projections, local maxima, histogram), not its "
                    "N-D arrays of samples");
  cli->budget.add_to(*command);
  return [cli]() {
    cli->engine.resolve();
    if (is_root_process()) check_output_writable(cli->out);
    const Dataset dataset = load_dataset(cli->dataset.root, cli->dataset.options(cli->engine.prepare.occupancy));
    const MountRotation mount = cli->mount.empty() ? dataset.mount : mount_from_name(cli->mount);
    LandscapeSpec spec;
    spec.centre = resolve_xi(cli->centre, dataset, mount);
    spec.mount = mount;
    spec.centre_time_offset_ms = cli->engine.time_offset_ms;
    add_curves(spec, parse_parameter_list(cli->curves), cli->curve_range_deg, cli->curve_step_deg, cli->curve_range_m,
               cli->curve_step_m, cli->curve_range_ms, cli->curve_step_ms);
    add_slices(spec, parse_parameter_pairs(cli->slices), cli->slice_range_deg, cli->slice_range_m, cli->slice_steps,
               cli->curve_range_ms);
    add_grid(spec, parse_parameter_list(cli->grid), cli->grid_range_deg, cli->grid_range_m, cli->grid_steps,
             cli->curve_range_ms);
    for (LandscapeSweep& sweep : spec.sweeps)
      if (sweep.group == "grids") sweep.keep_samples = cli->grid_samples;
    const double samples = landscape_evaluations(spec);
    if (samples > kMaxLandscapeSamples)
      throw std::invalid_argument("the landscape would have " + (std::ostringstream() << samples).str() +
                                  " samples; at most 2.5e8 (the checkpoint holds 32 bytes a sample)");
    const CostFunction cost = build_cost(dataset, cli->engine);
    const Eigen::Isometry3d T_centre = T_from_xi(spec.centre, mount);
    announce_work("landscape", samples, seconds_per_call([&] { cost.evaluate(T_centre); }), cli->budget);
    Progress progress("landscape rows", 0);
    const LandscapeRunInfo info = run_landscape(cost, spec, landscape_metadata(dataset, cli->engine, cli->dataset.pairing, cost, cli->centre),
                                                cli->out, progress.callback(), 0, process_farm());
    progress.finish();
    std::cout << "wrote " << cli->out << ": " << spec.sweeps.size() << " sweeps, " << info.rows_total << " rows ("
              << info.rows_resumed << " resumed), " << info.evaluations << " evaluations in " << info.seconds
              << " s (index " << cost.frames().front().index_name() << ")\n";
    return 0;
  };
}

}  // namespace liraco::app
