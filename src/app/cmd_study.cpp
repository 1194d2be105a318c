// liraco study: seeded trials over worlds x radar variants (docs/accuracy.md, "The sensor
// family"): how each estimate's error and reported sigma behave on sensors the cost does not
// model exactly.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <optional>
#include <sstream>

#include "calibrate_cli.hpp"
#include "engine_cli.hpp"
#include "liraco/app/commands.hpp"
#include "liraco/io/file_bytes.hpp"
#include "liraco/io/hdf5_file.hpp"
#include "liraco/io/pending_output.hpp"
#include "liraco/pipeline/calibrate_dataset.hpp"
#include "liraco/pipeline/model_variants.hpp"
#include "liraco/pipeline/trials.hpp"
#include "liraco/search/uncertainty.hpp"
#include "liraco/synth/scene_preset.hpp"
#include "liraco/synth/sensor_models.hpp"
#include "liraco/synth/sensor_variants.hpp"
#include "liraco/synth/synthetic_dataset.hpp"
#include "liraco/util/seeded_random.hpp"
#include "processes.hpp"
#include "progress.hpp"
#include "run_digest.hpp"
#include "trials_output.hpp"

namespace fs = std::filesystem;

namespace liraco::app {
namespace {

struct StudyCli {
  EngineCli engine;
  TrialsOptions trials;
  std::string scenes = "urban,suburban,parking-lot";
  int variants = 8;
  int first_variant = 1;
  int frames = 28;
  int lidar_beams = 0;
  bool lidar_uniform_beams = false;
  std::uint64_t seed = 1;
  bool no_model_spread = false;
  bool no_height_refinement = false;
  EchoOptions echo;
  std::string out = "study.h5";
};

std::vector<std::string> split(const std::string& text) {
  std::vector<std::string> items;
  std::stringstream stream(text);
  std::string item;
  while (std::getline(stream, item, ','))
    if (!item.empty()) items.push_back(item);
  return items;
}

// A world's truth: a Boreas-like mount, tilted and offset as real rigs are.
Xi world_truth(std::uint64_t world_seed) {
  SeededRandom random(world_seed * 7919ULL + 13);
  return {random.uniform(-0.6, 0.6), random.uniform(-0.6, 0.6), random.uniform(-3.0, -1.5),
          random.uniform(-0.1, 0.1), random.uniform(-0.1, 0.1), random.uniform(0.1, 0.35)};
}

// A fresh private folder for one simulated dataset, removed when done.
class ScratchFolder {
 public:
  ScratchFolder() {
    std::string pattern = (fs::temp_directory_path() / "liraco-study-XXXXXX").string();
    if (!mkdtemp(pattern.data())) throw std::runtime_error("study: cannot create a scratch folder in " + fs::temp_directory_path().string());
    path_ = pattern;
  }
  ~ScratchFolder() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  ScratchFolder(const ScratchFolder&) = delete;
  ScratchFolder& operator=(const ScratchFolder&) = delete;
  std::string dataset() const { return (fs::path(path_) / "dataset").string(); }

 private:
  std::string path_;
};

struct RunSummary {
  std::array<int, 6> flagged{}, within_bars{};
};

RunSummary summarise_run(const TrialsResult& r, const TrialsOptions& options) {
  RunSummary s;
  const ConstraintThresholds thresholds;
  for (std::size_t t = 0; t < r.ends.size(); ++t)
    for (int k = 0; k < 6; ++k) {
      if (r.reported_sigma[t][k] > (xi_param_is_angle(k) ? thresholds.sigma_deg : thresholds.sigma_m)) ++s.flagged[k];
      if (std::abs(r.ends[t][k] - r.truths[t][k]) <= options.success_tolerance[k]) ++s.within_bars[k];
    }
  return s;
}

void print_run(const std::string& name, const TrialsResult& r, const RunSummary& s) {
  std::cout << name << ": per parameter RMS error / median sigma / truth within 2 sigma / flagged / within the bars, of "
            << r.ends.size() << '\n';
  for (int k = 0; k < 6; ++k)
    std::cout << "  " << std::setw(10) << kXiNames[k] << std::fixed << std::setprecision(xi_param_is_angle(k) ? 3 : 4)
              << std::setw(9) << r.rms_error[k] << std::setw(9) << r.median_reported_sigma[k] << std::setw(4)
              << r.truth_within_two_sigma[k] << std::setw(4) << s.flagged[k] << std::setw(4) << s.within_bars[k] << '\n';
}

void write_run_attributes(Hdf5File& file, const std::string& group, const std::string& scene, int variant,
                          std::uint64_t world_seed, const Xi& truth, const RunSummary& s, const std::string& radar) {
  file.set_attribute(group, "scene", scene);
  file.set_attribute(group, "radar_variant", static_cast<std::int64_t>(variant));
  file.set_attribute(group, "world_seed", static_cast<std::int64_t>(world_seed));
  file.set_attribute(group, "truth_xi", std::vector<double>(truth.begin(), truth.end()));
  file.set_attribute(group, "radar", radar);
  file.set_attribute(group, "flagged", std::vector<double>(s.flagged.begin(), s.flagged.end()));
  file.set_attribute(group, "within_bars", std::vector<double>(s.within_bars.begin(), s.within_bars.end()));
}

// A name for each scene's runs: the preset's, or a scene file's stem (HDF5 group names hold no
// '/'), numbered when two would be the same.
std::vector<std::string> labels_of(const std::vector<std::string>& scenes) {
  std::vector<std::string> labels;
  for (const std::string& scene : scenes) {
    std::string label = std::filesystem::is_regular_file(scene) ? std::filesystem::path(scene).stem().string() : scene;
    std::replace(label.begin(), label.end(), '/', '_');
    if (label.empty()) label = "scene";
    const std::string base = label;
    for (int n = 2; std::find(labels.begin(), labels.end(), label) != labels.end(); ++n) label = base + "-" + std::to_string(n);
    labels.push_back(label);
  }
  return labels;
}

// The worlds are simulated from the scenes: one given as a file keys the resume checkpoint by
// its bytes too (an edited scene is another study).
std::string scenes_fingerprint(const std::vector<std::string>& scenes) {
  std::ostringstream out;
  out << "simulated";
  for (const std::string& scene : scenes)
    if (std::filesystem::is_regular_file(scene)) {
      const std::vector<std::uint8_t> bytes = read_file_bytes(scene);
      out << '|' << checkpoint_checksum(bytes.data(), bytes.size());
    }
  return out.str();
}

}  // namespace


CommandRunner add_study_command(CLI::App& app) {
  auto cli = std::make_shared<StudyCli>();
  CLI::App* command = app.add_subcommand(
      "study", "seeded trials over simulated worlds x radar variants: per variant error, spread, reported sigma, flags (HDF5)");
  cli->engine.add_to(*command);
  TrialsOptions& t = cli->trials;
  t.trials = 5;
  command->add_option("--scenes", cli->scenes, "scene presets (or .json files), one world each")->capture_default_str();
  command->add_option("--variants", cli->variants, "radar variants per world (simulate --radar-variant seeds)")->capture_default_str();
  command->add_option("--first-variant", cli->first_variant, "the first variant's seed (0: the rig's preset radar)")
      ->capture_default_str();
  command->add_option("--frames", cli->frames, "stationary frames per world")->capture_default_str();
  command->add_option("--lidar-beams", cli->lidar_beams, "fewer LiDAR beams (0: the Alpha-Prime's 128)")->capture_default_str();
  command->add_flag("--lidar-uniform-beams", cli->lidar_uniform_beams, "the LiDAR's beams evenly spaced");
  command->add_option("--trials", t.trials, "guesses per world and variant")->capture_default_str();
  command->add_option("--spread-deg", t.spread_deg, "guesses within truth +- this [deg]")->capture_default_str();
  command->add_option("--spread-m", t.spread_m, "guesses within truth +- this [m]")->capture_default_str();
  command->add_option("--seed", cli->seed, "worlds, truths and guesses")->capture_default_str();
  add_optimiser_options(*command, t.calibration);
  command->add_flag("!--no-profile", t.profile, "skip the profile intervals (faster)");
  command->add_flag("--no-model-spread", cli->no_model_spread, "leave the alternative sensor models out of sigma");
  command->add_flag("--no-height-refinement", cli->no_height_refinement,
                    "keep the objective's own roll, pitch and t_z (no refinement on the echo objective)");
  command->add_option("--antenna-tilt-sigma", t.antenna_tilt_sigma_deg, "as calibrate --antenna-tilt-sigma [deg]")
      ->capture_default_str();
  add_echo_options(*command, cli->echo);
  command->add_option("--out", cli->out, "HDF5 file")->capture_default_str();
  return [cli, command]() {
    const std::vector<std::string> scenes = split(cli->scenes);
    if (scenes.empty()) throw std::invalid_argument("--scenes: give at least one scene");
    if (cli->variants < 1 || cli->variants > 1000 || cli->first_variant < 0)
      throw std::invalid_argument("--variants must be 1 to 1000 and --first-variant at least 0");
    if (cli->frames < 1 || cli->frames > 10000) throw std::invalid_argument("--frames must be 1 to 10000");
    if (cli->trials.trials < 1 || cli->trials.trials > 100000) throw std::invalid_argument("--trials must be 1 to 100000");
    check_antenna_tilt_sigma(cli->trials.antenna_tilt_sigma_deg);
    for (const std::string& scene : scenes) load_scene_preset(scene);  // a bad name fails before any work
    // Under mpirun every rank simulates each world itself (seeded: the same data) and the trials
    // are spread; the root alone writes and prints.
    const bool root = is_root_process();
    if (root) {
      check_output_writable(cli->out);
      check_checkpoint_path(cli->out + ".partial");  // a link there is refused before any work
    }
    cli->trials.calibration.bound_deg = std::max(cli->trials.calibration.bound_deg, 2.0 * cli->trials.spread_deg);
    cli->trials.calibration.bound_m = std::max(cli->trials.calibration.bound_m, 2.0 * cli->trials.spread_m);
    cli->trials.calibration.validate();
    cli->engine.resolve();
    std::optional<PendingOutput> output;
    std::optional<Hdf5File> file;
    if (root) {
      output.emplace(cli->out);
      file.emplace(Hdf5File::create_output(*output));
      file->set_attribute("/", "liraco_version", std::string(LIRACO_VERSION));
      file->set_attribute("/", "seed", static_cast<std::int64_t>(cli->seed));
      file->set_attribute("/", "scenes", scenes);
      file->set_attribute("/", "parameter_names", std::vector<std::string>(kXiNames.begin(), kXiNames.end()));
      file->set_attribute("/", "objective", std::string(objective_name(cli->engine.cost.objective)));
      file->set_attribute("/", "model_spread", static_cast<std::int64_t>(!cli->no_model_spread));
      file->set_attribute("/", "height_refinement", static_cast<std::int64_t>(!cli->no_height_refinement));
      file->set_attribute("/", "antenna_tilt_sigma_deg", cli->trials.antenna_tilt_sigma_deg);
      file->set_attribute("/", "echo_cell_bins", static_cast<std::int64_t>(cli->echo.bins_per_cell));
      file->set_attribute("/", "success_tolerance",
                          std::vector<double>(cli->trials.success_tolerance.begin(), cli->trials.success_tolerance.end()));
      file->create_group("/runs");
    }
    // Finished trials go to OUT.partial (on the root), section = the run; a rerun of the same
    // command resumes them (its worlds are simulated again: seeded, the same data; a scene file edited
    // in between starts afresh).
    std::optional<TaskCheckpoint> checkpoint;
    if (root) {
      checkpoint.emplace(cli->out + ".partial", run_digest(*command, scenes_fingerprint(scenes)));
      if (checkpoint->resumed_count() > 0)
        std::cout << "study: " << checkpoint->resumed_count() << " finished trials resumed from " << checkpoint->path() << '\n';
    }
    const std::vector<std::string> scene_labels = labels_of(scenes);
    const int runs = static_cast<int>(scenes.size()) * cli->variants;
    int run = 0;
    // Every trial of every run is one step.
    Progress progress("study trials", static_cast<std::size_t>(runs) * static_cast<std::size_t>(cli->trials.trials));
    for (std::size_t s = 0; s < scenes.size(); ++s)
      for (int v = cli->first_variant; v < cli->first_variant + cli->variants; ++v, ++run) {
        const std::uint64_t world_seed = cli->seed * 100003ULL + s * 1009ULL + static_cast<std::uint64_t>(v);
        SyntheticDatasetOptions sim;
        sim.scene = scenes[s];
        sim.frames = cli->frames;
        sim.seed = world_seed;
        sim.truth_xi = world_truth(world_seed);
        sim.radar_variant_seed = static_cast<std::uint64_t>(v);
        sim.lidar_beams = cli->lidar_beams;
        sim.lidar_uniform_beams = cli->lidar_uniform_beams;
        const RadarModel radar = v == 0 ? load_radar_model("navtech-cir304h") : radar_variant(load_radar_model("navtech-cir304h"), v);
        ScratchFolder scratch;
        write_synthetic_dataset(scratch.dataset(), sim);
        const Dataset dataset = load_dataset(scratch.dataset(), DatasetOptions{});
        EngineCli engine = cli->engine;
        const CostFunction cost = build_cost(dataset, engine);
        TrialsOptions options = cli->trials;
        options.seed = world_seed;
        const ModelVariants variants = model_variants_of(dataset, engine);
        if (!cli->no_model_spread) options.model_variants = &variants;
        std::optional<EchoCorrelation> echo;
        if (!cli->no_height_refinement)
          echo = echo_objective_of(dataset, engine, options.calibration.locked, cli->echo);
        options.echo_objective = echo ? &*echo : nullptr;
        const auto trials_before = static_cast<std::size_t>(run) * static_cast<std::size_t>(cli->trials.trials);
        const TrialsResult result = run_trials(
            cost, dataset.mount, sim.truth_xi, options,
            [&](int done, int) { progress.update(trials_before + static_cast<std::size_t>(done)); }, process_farm(),
            {checkpoint ? &*checkpoint : nullptr, static_cast<std::size_t>(run)});
        if (!root) continue;
        const std::string name = scene_labels[s] + "_v" + std::to_string(v);
        const std::string group = "/runs/" + name;
        file->create_group(group);
        write_trials_result(*file, group, result);
        const RunSummary summary = summarise_run(result, options);
        write_run_attributes(*file, group, scenes[s], v, world_seed, sim.truth_xi, summary, describe_radar_beam(radar));
        file->flush();
        std::cout << "[" << run + 1 << "/" << runs << "] " << describe_radar_beam(radar) << '\n';
        print_run(name, result, summary);
        std::cout << std::flush;
      }
    if (!root) return 0;
    progress.finish();
    file->close();
    output->commit();
    if (checkpoint) checkpoint->remove();
    std::cout << "wrote " << cli->out << " (" << runs << " worlds x variants, " << cli->trials.trials << " trials each)\n";
    return 0;
  };
}

}  // namespace liraco::app
