// liraco convexity FILE.h5: local maxima, basins and sharpness of every curve and slice, and
// the curvature at the centre with its poorly constrained directions.
#include <Eigen/Core>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>

#include "liraco/app/commands.hpp"
#include "liraco/util/input_error.hpp"
#include "liraco/geometry/extrinsic.hpp"
#include "liraco/io/hdf5_file.hpp"
#include "liraco/search/landscape_analysis.hpp"
#include "liraco/search/uncertainty.hpp"

namespace liraco::app {
namespace {

struct ConvexityCli {
  std::string file;
  std::string objective = "phi";
  double window_deg = 1.0, window_m = 0.2;
  bool json = false;
};

// A sweep's values must match its axes (and not be empty) before any is read by index.
void check_sizes(const std::string& file, const std::string& sweep, std::size_t values, std::size_t expected) {
  if (values == 0 || values != expected)
    throw InputError(file, sweep + " holds " + std::to_string(values) + " values for axes of " + std::to_string(expected));
}

// Samples of the curves and slices within the window around the centre, as 6-D offsets.
void collect_samples(const Hdf5File& file, const ConvexityCli& cli, const std::vector<double>& centre,
                     std::vector<Eigen::VectorXd>& offsets, std::vector<double>& values) {
  auto inside = [&](int p, double offset) { return std::abs(offset) <= (xi_param_is_angle(p) ? cli.window_deg : cli.window_m) + 1e-9; };
  for (const std::string& name : file.children("/curves")) {
    const int p = xi_param_from_name(name);
    if (p < 0) continue;  // the time offset: curve metrics only, not in the extrinsic's Hessian
    const auto axis = file.read_doubles("/curves/" + name + "/axis0"), v = file.read_doubles("/curves/" + name + "/" + cli.objective);
    check_sizes(cli.file, "/curves/" + name, v.size(), axis.size());
    for (std::size_t i = 0; i < axis.size(); ++i) {
      Eigen::VectorXd d = Eigen::VectorXd::Zero(6);
      d(p) = axis[i] - centre[static_cast<std::size_t>(p)];
      if (inside(p, d(p))) {
        offsets.push_back(d);
        values.push_back(v[i]);
      }
    }
  }
  for (const std::string& name : file.children("/slices")) {
    const std::string path = "/slices/" + name;
    const auto split = name.find("__");
    const int a = xi_param_from_name(name.substr(0, split)), b = xi_param_from_name(name.substr(split + 2));
    if (a < 0 || b < 0) continue;
    const auto axis0 = file.read_doubles(path + "/axis0"), axis1 = file.read_doubles(path + "/axis1");
    const auto v = file.read_doubles(path + "/" + cli.objective);
    check_sizes(cli.file, path, v.size(), axis0.size() * axis1.size());
    for (std::size_t r = 0; r < axis0.size(); ++r)
      for (std::size_t c = 0; c < axis1.size(); ++c) {
        Eigen::VectorXd d = Eigen::VectorXd::Zero(6);
        d(a) = axis0[r] - centre[static_cast<std::size_t>(a)];
        d(b) = axis1[c] - centre[static_cast<std::size_t>(b)];
        if (inside(a, d(a)) && inside(b, d(b)) && d(a) != 0.0 && d(b) != 0.0) {
          offsets.push_back(d);
          values.push_back(v[r * axis1.size() + c]);
        }
      }
  }
}

nlohmann::json analyse_file(const ConvexityCli& cli) {
  const Hdf5File file = Hdf5File::open_read_only(cli.file);
  nlohmann::json out;
  out["file"] = cli.file;
  out["objective"] = cli.objective;
  if (!H5Aexists_by_name(file.id(), "/", "centre_xi", H5P_DEFAULT))
    throw InputError(cli.file, "not a liraco landscape (no centre_xi)");
  const std::vector<double> centre = file.double_attribute("/", "centre_xi");
  if (centre.size() != 6) throw InputError(cli.file, "centre_xi does not hold 6 values");
  out["centre_xi"] = centre;
  nlohmann::json curves = nlohmann::json::object();
  for (const std::string& name : file.children("/curves")) {
    const auto axis = file.read_doubles("/curves/" + name + "/axis0");
    const auto v = file.read_doubles("/curves/" + name + "/" + cli.objective);
    check_sizes(cli.file, "/curves/" + name, v.size(), axis.size());
    const CurveAnalysis a = analyse_curve(axis, v);
    curves[name] = {{"peak_at", axis[a.peak_index]},
                    {"peak_offset_from_centre", axis[a.peak_index] - axis[axis.size() / 2]},  // curves are symmetric
                    {"local_maxima", a.local_maxima},
                    {"basin_width", a.basin_width},
                    {"sharpness", a.sharpness}};
  }
  out["curves"] = curves;
  nlohmann::json slices = nlohmann::json::object();
  for (const std::string& name : file.children("/slices")) {
    const std::string path = "/slices/" + name;
    const auto axis0 = file.read_doubles(path + "/axis0"), axis1 = file.read_doubles(path + "/axis1");
    const auto v = file.read_doubles(path + "/" + cli.objective);
    check_sizes(cli.file, path, v.size(), axis0.size() * axis1.size());
    const SliceAnalysis a = analyse_slice(axis0, axis1, v);
    slices[name] = {{"peak_at", {axis0[a.peak_row], axis1[a.peak_column]}},
                    {"local_maxima", a.local_maxima},
                    {"basin_area", a.basin_area},
                    {"basin_fraction", a.basin_fraction}};
  }
  out["slices"] = slices;
  std::vector<Eigen::VectorXd> offsets;
  std::vector<double> values;
  collect_samples(file, cli, centre, offsets, values);
  std::vector<int> parameters;
  for (const std::string& name : file.children("/curves"))
    if (xi_param_from_name(name) >= 0) parameters.push_back(xi_param_from_name(name));
  std::sort(parameters.begin(), parameters.end());
  if (!parameters.empty()) {
    std::vector<Eigen::VectorXd> reduced;
    for (const auto& d : offsets) {
      Eigen::VectorXd r(static_cast<int>(parameters.size()));
      for (std::size_t k = 0; k < parameters.size(); ++k) r(static_cast<int>(k)) = d(parameters[k]);
      reduced.push_back(r);
    }
    const Uncertainty u = fit_uncertainty(parameters, reduced, values);
    nlohmann::json per = nlohmann::json::object();
    for (std::size_t k = 0; k < parameters.size(); ++k)
      per[kXiNames[parameters[k]]] = {{"sigma", std::isfinite(u.sigma[k]) ? nlohmann::json(u.sigma[k]) : nlohmann::json("unbounded")},
                                      {"poorly_constrained", static_cast<bool>(u.poorly_constrained[k])}};
    nlohmann::json directions = nlohmann::json::array();
    for (int e = 0; e < u.eigenvalues.size(); ++e) {
      nlohmann::json vector = nlohmann::json::object();
      for (std::size_t k = 0; k < parameters.size(); ++k) vector[kXiNames[parameters[k]]] = u.eigenvectors(static_cast<int>(k), e);
      const double sigma = u.eigen_sigma[static_cast<std::size_t>(e)];
      directions.push_back({{"curvature", u.eigenvalues(e)},
                            {"sigma", std::isfinite(sigma) ? nlohmann::json(sigma) : nlohmann::json("unbounded")},
                            {"direction", vector}});
    }
    out["hessian_at_centre"] = {{"window_deg", cli.window_deg}, {"window_m", cli.window_m}, {"samples", values.size()},
                                {"roughness", u.roughness}, {"parameters", per}, {"directions_weakest_first", directions},
                                {"note", slices.empty() ? "no slices: cross terms are not identified" : "cross terms from the slices present"}};
  }
  return out;
}

void print_text(const nlohmann::json& out) {
  std::cout << "landscape " << out["file"].get<std::string>() << " (" << out["objective"].get<std::string>() << ")\n";
  std::cout << std::setw(12) << "curve" << std::setw(12) << "peak off" << std::setw(8) << "maxima" << std::setw(12)
            << "basin" << std::setw(12) << "sharpness" << '\n' << std::fixed;
  for (const auto& [name, c] : out["curves"].items())
    std::cout << std::setw(12) << name << std::setprecision(3) << std::setw(12) << c["peak_offset_from_centre"].get<double>()
              << std::setw(8) << c["local_maxima"].get<int>() << std::setw(12) << c["basin_width"].get<double>()
              << std::setprecision(4) << std::setw(12) << c["sharpness"].get<double>() << '\n';
  for (const auto& [name, s] : out["slices"].items())
    std::cout << "slice " << name << ": " << s["local_maxima"].get<int>() << " local maxima, basin area "
              << std::setprecision(3) << s["basin_area"].get<double>() << " (" << std::setprecision(1)
              << 100.0 * s["basin_fraction"].get<double>() << "% of the slice)\n";
  if (!out.contains("hessian_at_centre")) return;
  const auto& h = out["hessian_at_centre"];
  std::cout << "curvature at the centre (" << h["samples"] << " samples, " << h["note"].get<std::string>() << "):\n";
  for (const auto& [name, p] : h["parameters"].items()) {
    std::cout << "  " << std::setw(10) << name << "  ~sigma ";
    if (p["sigma"].is_number()) std::cout << std::setprecision(4) << p["sigma"].get<double>();
    else std::cout << "unbounded";
    std::cout << (p["poorly_constrained"].get<bool>() ? "  POORLY CONSTRAINED" : "") << '\n';
  }
  const auto& weakest = h["directions_weakest_first"][0];
  std::cout << "  weakest direction:";
  for (const auto& [name, v] : weakest["direction"].items()) std::cout << ' ' << name << '=' << std::setprecision(2) << v.get<double>();
  std::cout << '\n';
}

}  // namespace

CommandRunner add_convexity_command(CLI::App& app) {
  auto cli = std::make_shared<ConvexityCli>();
  CLI::App* command = app.add_subcommand("convexity", "local maxima, basins, sharpness and curvature of a landscape file");
  command->add_option("file", cli->file, "a landscape HDF5 file")->required();
  command->add_option("--objective", cli->objective, "phi or normalised")->capture_default_str();
  command->add_option("--window-deg", cli->window_deg, "curvature window for angles")->capture_default_str();
  command->add_option("--window-m", cli->window_m, "curvature window for translations")->capture_default_str();
  command->add_flag("--json", cli->json, "print JSON");
  return [cli]() {
    if (cli->objective != "phi" && cli->objective != "normalised") throw std::invalid_argument("--objective: phi or normalised");
    if (!(cli->window_deg > 0.0 && cli->window_deg <= 180.0) || !(cli->window_m > 0.0 && cli->window_m <= 100.0))
      throw std::invalid_argument("--window-deg must be in (0, 180] and --window-m in (0, 100]");
    const nlohmann::json out = analyse_file(*cli);
    if (cli->json)
      std::cout << out.dump(2) << '\n';
    else
      print_text(out);
    return 0;
  };
}

}  // namespace liraco::app
