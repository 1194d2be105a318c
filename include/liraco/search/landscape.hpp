#pragma once
// Cost landscapes: 1-D curves, 2-D slices and N-D grids of the cost around a centre xi,
// written to HDF5 (docs/hdf5-schema.md). Resumable: each row is checkpointed in order into
// OUT.partial (io/landscape_checkpoint.hpp, every row checksummed); a rerun with the same
// arguments continues after the last good row, and OUT appears only when every row is done,
// written from the checkpoint (rank 0 holds only the grids' objectives, for their reductions).
#include <functional>
#include <string>
#include <vector>

#include "liraco/cost/extrinsic_objective.hpp"
#include "liraco/geometry/extrinsic.hpp"
#include "liraco/util/task_farm.hpp"

namespace liraco {

// Landscape parameters: 0..5 index xi; this one is the LiDAR time offset [ms] (driving data:
// it moves each frame's points by the sweep's ego-motion, CostFunction::evaluate_at).
constexpr int kTimeOffsetParameter = 6;
const char* landscape_parameter_name(int parameter);  // kXiNames, or "time_offset_ms"
const char* landscape_parameter_unit(int parameter);  // deg, m or ms

struct LandscapeAxis {
  int parameter = 0;             // index into xi, or kTimeOffsetParameter
  std::vector<double> offsets;   // relative to the centre, in xi units
};

struct LandscapeSweep {
  std::string group;  // "curves", "slices" or "grids"
  std::vector<LandscapeAxis> axes;
  bool keep_samples = true;  // false: the file holds the axes and (a grid's) reductions, not the samples
  std::string name() const;  // e.g. "yaw_deg" or "roll_deg__pitch_deg"
  std::size_t samples() const;
};

struct LandscapeSpec {
  Xi centre{};
  double centre_time_offset_ms = 0.0;
  MountRotation mount;
  std::vector<LandscapeSweep> sweeps;
};

// At most this many samples on one axis; the whole landscape's size is the caller's to check.
constexpr std::size_t kMaxAxisSamples = 1000001;
// Offsets -range..range in `step` (both ends included when range is a whole number of steps).
std::vector<double> symmetric_offsets(double range, double step);
// `samples` offsets spaced evenly from -range to +range (both ends included).
std::vector<double> evenly_spaced_offsets(double range, int samples);
// The paper's spans for the six curves (its convexity figure).
constexpr double kPaperCurveRangeDeg = 5.0, kPaperCurveStepDeg = 0.1;
constexpr double kPaperCurveRangeM = 2.0, kPaperCurveStepM = 0.05;
// The six curves: +-range_deg in step_deg for angles, +-range_m in step_m for translations.
// The time offset's axis spans +-range_ms (curves: in step_ms).
void add_curves(LandscapeSpec& spec, const std::vector<int>& parameters, double range_deg, double step_deg,
                double range_m, double step_m, double range_ms = 50.0, double step_ms = 2.5);
void add_slices(LandscapeSpec& spec, const std::vector<std::pair<int, int>>& pairs, double range_deg,
                double range_m, int steps, double range_ms = 50.0);
void add_grid(LandscapeSpec& spec, const std::vector<int>& parameters, double range_deg, double range_m, int steps,
              double range_ms = 50.0);
// "roll,yaw,x,time" -> indices; "all" -> 0..5 (the extrinsic). Throws std::invalid_argument.
std::vector<int> parse_parameter_list(const std::string& text);
// "roll:pitch,yaw:x" or "all" (the 15 pairs).
std::vector<std::pair<int, int>> parse_parameter_pairs(const std::string& text);

// Attributes written on the root group; `describe()` (for the resume check) covers all of them.
struct LandscapeMetadata {
  std::vector<std::pair<std::string, std::string>> text;
  std::vector<std::pair<std::string, double>> numbers;
};

struct LandscapeRunInfo {
  std::size_t rows_total = 0;
  std::size_t rows_resumed = 0;  // rows found done from an earlier, interrupted run
  std::size_t evaluations = 0;   // in this run
  double seconds = 0.0;
};

using LandscapeProgress = std::function<void(std::size_t rows_done, std::size_t rows_total)>;

// Never more samples than this: run_landscape keeps a grid's objective in memory (8 bytes a
// sample) and every sample in the checkpoint (32 bytes); sample_landscape every sample (32).
constexpr double kMaxLandscapeSamples = 2.5e8;
// Cost evaluations the spec asks for (a double: it may exceed any integer type).
double landscape_evaluations(const LandscapeSpec& spec);

// The values of one sweep, row-major (the last axis fastest), as the HDF5 file stores them.
struct SweepValues {
  std::vector<double> phi, normalised, objective;
  std::vector<std::int64_t> contained_points;
};

// Every sweep's values in memory, in spec order (no file; the same numbers run_landscape writes).
std::vector<SweepValues> sample_landscape(const ExtrinsicObjective& cost, const LandscapeSpec& spec,
                                          const LandscapeProgress& progress = {});

// Writes OUT; throws InputError on HDF5 faults, std::invalid_argument for a spec beyond
// kMaxLandscapeSamples. `stop_after_rows` (tests) ends early, leaving
// a resumable partial file, when > 0. The rows are the farm's tasks: on several processes the
// root alone checkpoints and writes, and the file is the one a single process writes (the
// values of /timing aside); the others return an empty info.
LandscapeRunInfo run_landscape(const ExtrinsicObjective& cost, const LandscapeSpec& spec, const LandscapeMetadata& metadata,
                               const std::string& out_path, const LandscapeProgress& progress = {},
                               std::size_t stop_after_rows = 0, const TaskFarm& farm = serial_task_farm());

}  // namespace liraco
