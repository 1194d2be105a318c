#include "liraco/pipeline/certificate_file.hpp"

#include "liraco/io/extrinsic_file.hpp"
#include "liraco/io/hdf5_file.hpp"

namespace liraco {
namespace {

std::vector<double> as_vector(const Xi& xi) { return std::vector<double>(xi.begin(), xi.end()); }


void write_rows(Hdf5File& file, const std::string& name, const std::vector<std::vector<double>>& rows, hsize_t width) {
  file.create_double_dataset(name, {static_cast<hsize_t>(rows.size()), width});
  std::vector<double> flat;
  flat.reserve(rows.size() * width);
  for (const auto& row : rows) flat.insert(flat.end(), row.begin(), row.end());
  if (!rows.empty()) file.write_all_doubles(name, flat);
}

void write_column(Hdf5File& file, const std::string& name, const std::vector<double>& values) {
  file.create_double_dataset(name, {static_cast<hsize_t>(values.size())});
  if (!values.empty()) file.write_all_doubles(name, values);
}

}  // namespace

void write_certificate_file(const std::string& path, const Certificate& c) {
  PendingOutput output(path);
  {
    Hdf5File file = Hdf5File::create_output(output);
    file.create_group("/certificate");
    file.set_attribute("/certificate", "best", c.best);
    file.set_attribute("/certificate", "upper_bound", c.upper_bound);
    file.set_attribute("/certificate", "gap", c.gap);
    file.set_attribute("/certificate", "target_gap", c.target_gap);
    file.set_attribute("/certificate", "certified", static_cast<std::int64_t>(c.certified));
    file.set_attribute("/certificate", "stop_reason", c.stop_reason);
    file.set_attribute("/certificate", "boxes", static_cast<std::int64_t>(c.boxes));
    file.set_attribute("/certificate", "evaluations", static_cast<std::int64_t>(c.evaluations));
    file.set_attribute("/certificate", "refinements", static_cast<std::int64_t>(c.refinements));
    file.set_attribute("/certificate", "seconds", c.seconds);
    file.set_attribute("/certificate", "optimum_xi", as_vector(c.optimum));
    file.set_attribute("/certificate", "box_lower_xi", as_vector(c.box.lower));
    file.set_attribute("/certificate", "box_upper_xi", as_vector(c.box.upper));
    file.set_attribute("/certificate", "characteristic_range_m", c.characteristic_range_m);
    file.set_attribute("/certificate", "batch", static_cast<std::int64_t>(c.batch));
    file.set_attribute("/certificate", "free_parameters", free_parameter_names(c.locked));
    file.set_attribute("/certificate", "parameter_names", std::vector<std::string>(kXiNames.begin(), kXiNames.end()));
    std::vector<std::string> fates;
    for (int f = 0; f < 4; ++f) fates.emplace_back(box_fate_name(static_cast<BoxFate>(f)));
    file.create_group("/certificate/boxes");
    file.set_attribute("/certificate/boxes", "fate_names", fates);
    std::vector<std::vector<double>> lower, upper;
    std::vector<std::vector<double>> best_xi;
    std::vector<double> bound, value, best_value, parent, depth, fate;
    for (const SearchBox& box : c.tree) {
      lower.push_back(as_vector(box.lower));
      upper.push_back(as_vector(box.upper));
      bound.push_back(box.bound);
      value.push_back(box.centre_value);
      best_xi.push_back(as_vector(box.best_xi));
      best_value.push_back(box.best_value);
      parent.push_back(static_cast<double>(box.parent));
      depth.push_back(box.depth);
      fate.push_back(static_cast<double>(box.fate));
    }
    write_rows(file, "/certificate/boxes/lower_xi", lower, 6);
    write_rows(file, "/certificate/boxes/upper_xi", upper, 6);
    write_column(file, "/certificate/boxes/upper_bound", bound);
    write_column(file, "/certificate/boxes/centre_value", value);
    write_rows(file, "/certificate/boxes/best_xi", best_xi, 6);
    write_column(file, "/certificate/boxes/best_value", best_value);
    write_column(file, "/certificate/boxes/parent", parent);
    write_column(file, "/certificate/boxes/depth", depth);
    write_column(file, "/certificate/boxes/fate", fate);
    file.create_group("/certificate/regions");
    std::vector<std::vector<double>> region_lower, region_upper, region_best;
    std::vector<double> region_value, region_bound, region_boxes;
    for (const CertifiedRegion& region : c.regions) {
      region_lower.push_back(as_vector(region.lower));
      region_upper.push_back(as_vector(region.upper));
      region_best.push_back(as_vector(region.best_xi));
      region_value.push_back(region.best_value);
      region_bound.push_back(region.upper_bound);
      region_boxes.push_back(static_cast<double>(region.boxes));
    }
    write_rows(file, "/certificate/regions/lower_xi", region_lower, 6);
    write_rows(file, "/certificate/regions/upper_xi", region_upper, 6);
    write_rows(file, "/certificate/regions/best_xi", region_best, 6);
    write_column(file, "/certificate/regions/best_value", region_value);
    write_column(file, "/certificate/regions/upper_bound", region_bound);
    write_column(file, "/certificate/regions/boxes", region_boxes);
    std::vector<std::vector<double>> trace;
    for (const GapStep& step : c.trace)
      trace.push_back({step.seconds, static_cast<double>(step.boxes), step.best, step.upper_bound});
    write_rows(file, "/certificate/trace", trace, 4);
    file.set_attribute("/certificate/trace", "columns",
                       std::vector<std::string>{"seconds", "boxes", "best", "upper_bound"});
  }
  output.commit();
}

nlohmann::json certificate_json(const Certificate& c) {
  nlohmann::json regions = nlohmann::json::array();
  for (const CertifiedRegion& region : c.regions)
    regions.push_back({{"lower", xi_to_json(region.lower)},
                       {"upper", xi_to_json(region.upper)},
                       {"best_xi", xi_to_json(region.best_xi)},
                       {"best_value", region.best_value},
                       {"upper_bound", region.upper_bound},
                       {"boxes", region.boxes}});
  return {{"objective", "phi"},
          {"gap", c.gap},
          {"target_gap", c.target_gap},
          {"certified", c.certified},
          {"stop_reason", c.stop_reason},
          {"best", c.best},
          {"upper_bound", c.upper_bound},
          {"optimum", xi_to_json(c.optimum)},
          {"box", {{"lower", xi_to_json(c.box.lower)}, {"upper", xi_to_json(c.box.upper)}}},
          {"free_parameters", free_parameter_names(c.locked)},
          {"characteristic_range_m", c.characteristic_range_m},
          {"batch", c.batch},
          {"boxes", c.boxes},
          {"evaluations", c.evaluations},
          {"refinements", c.refinements},
          {"seconds", c.seconds},
          {"regions", regions}};
}

}  // namespace liraco
