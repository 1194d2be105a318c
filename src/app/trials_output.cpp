#include "trials_output.hpp"

namespace liraco::app {

void write_trials_result(Hdf5File& file, const std::string& group, const TrialsResult& r) {
  const std::size_t n = r.starts.size();
  auto write_matrix = [&](const std::string& name, const std::vector<Xi>& rows) {
    file.create_double_dataset(group + name, {n, 6});
    for (std::size_t i = 0; i < n; ++i) file.write_double_row(group + name, i, std::vector<double>(rows[i].begin(), rows[i].end()));
  };
  auto write_vector = [&](const std::string& name, const std::vector<double>& values) {
    file.create_double_dataset(group + name, {n});
    file.write_double_row(group + name, 0, values);
  };
  write_matrix("/start_xi", r.starts);
  write_matrix("/end_xi", r.ends);
  write_matrix("/truth_xi", r.truths);
  write_vector("/objective_start", r.objective_start);
  write_vector("/objective_end", r.objective_end);
  write_vector("/evaluations", std::vector<double>(r.evaluations.begin(), r.evaluations.end()));
  file.create_int64_dataset(group + "/trial_seed", {n});
  file.write_int64_row(group + "/trial_seed", 0, std::vector<std::int64_t>(r.seeds.begin(), r.seeds.end()));
  if (!r.reported_sigma.empty()) write_matrix("/reported_sigma", r.reported_sigma);
  if (!r.search_ends.empty()) {
    write_matrix("/search_end_xi", r.search_ends);
    write_matrix("/search_sigma", r.search_sigma);
  }
  std::vector<double> success;
  for (bool s : r.success) success.push_back(s ? 1.0 : 0.0);
  write_vector("/success", success);
  const std::string object = group.empty() ? "/" : group;
  if (!r.certified_gap.empty()) {
    write_vector("/certified_gap", r.certified_gap);
    write_vector("/search_gap", r.search_gap);
    write_vector("/search_shortfall", r.search_shortfall);
    write_vector("/certified_best", r.certified_best);
    write_vector("/certified_adopted", std::vector<double>(r.certified_adopted.begin(), r.certified_adopted.end()));
    write_vector("/search_within_gap", std::vector<double>(r.search_within_gap.begin(), r.search_within_gap.end()));
    file.set_attribute(object, "searches_within_gap", static_cast<std::int64_t>(r.searches_within_gap()));
  }
  file.set_attribute(object, "mean_error", std::vector<double>(r.mean_error.begin(), r.mean_error.end()));
  file.set_attribute(object, "std_error", std::vector<double>(r.std_error.begin(), r.std_error.end()));
  if (!r.reported_sigma.empty()) {
    file.set_attribute(object, "median_reported_sigma",
                       std::vector<double>(r.median_reported_sigma.begin(), r.median_reported_sigma.end()));
    file.set_attribute(object, "rms_reported_sigma",
                       std::vector<double>(r.rms_reported_sigma.begin(), r.rms_reported_sigma.end()));
    file.set_attribute(object, "within_two_sigma",
                       std::vector<double>(r.within_two_sigma.begin(), r.within_two_sigma.end()));
    file.set_attribute(object, "truth_within_two_sigma",
                       std::vector<double>(r.truth_within_two_sigma.begin(), r.truth_within_two_sigma.end()));
  }
  file.set_attribute(object, "rms_error", std::vector<double>(r.rms_error.begin(), r.rms_error.end()));
  file.set_attribute(object, "successes", static_cast<std::int64_t>(r.successes()));
}

}  // namespace liraco::app
