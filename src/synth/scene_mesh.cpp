#include "liraco/synth/scene_mesh.hpp"

#include <algorithm>
#include <cmath>

#include "liraco/geometry/rotation.hpp"
#include "liraco/util/seeded_random.hpp"

namespace liraco {

std::uint32_t SceneMesh::add_material(const SurfaceMaterial& material) {
  materials_.push_back(material);
  return static_cast<std::uint32_t>(materials_.size() - 1);
}

std::uint32_t SceneMesh::add_vertex(double x, double y, double z) {
  vertices_.emplace_back(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z));
  return static_cast<std::uint32_t>(vertices_.size() - 1);
}

void SceneMesh::add_triangle(std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t material) {
  triangles_.push_back({a, b, c});
  triangle_material_.push_back(material);
}

void SceneMesh::add_quad(std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d, std::uint32_t material) {
  add_triangle(a, b, c, material);
  add_triangle(a, c, d, material);
}

void SceneMesh::add_tapered_box(double x_m, double y_m, double yaw_rad, Eigen::Vector2d bottom_half_m,
                                Eigen::Vector2d top_half_m, double z_bottom_m, double z_top_m, std::uint32_t material) {
  const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
  std::uint32_t corner[2][4];
  constexpr double kSigns[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
  for (int level = 0; level < 2; ++level) {
    const Eigen::Vector2d half = level == 0 ? bottom_half_m : top_half_m;
    for (int k = 0; k < 4; ++k) {
      const double u = kSigns[k][0] * half.x(), v = kSigns[k][1] * half.y();
      corner[level][k] = add_vertex(x_m + c * u - s * v, y_m + s * u + c * v, level == 0 ? z_bottom_m : z_top_m);
    }
  }
  for (int k = 0; k < 4; ++k) {
    const int n = (k + 1) % 4;
    add_quad(corner[0][k], corner[0][n], corner[1][n], corner[1][k], material);
  }
  add_quad(corner[1][0], corner[1][1], corner[1][2], corner[1][3], material);
  add_quad(corner[0][0], corner[0][3], corner[0][2], corner[0][1], material);
}

void SceneMesh::add_gable_roof(double x_m, double y_m, double yaw_rad, Eigen::Vector2d half_m, double z_eaves_m,
                               double z_ridge_m, std::uint32_t material) {
  const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
  const auto at = [&](double u, double v, double z) { return add_vertex(x_m + c * u - s * v, y_m + s * u + c * v, z); };
  const std::uint32_t a = at(-half_m.x(), -half_m.y(), z_eaves_m), b = at(half_m.x(), -half_m.y(), z_eaves_m);
  const std::uint32_t cc = at(half_m.x(), half_m.y(), z_eaves_m), d = at(-half_m.x(), half_m.y(), z_eaves_m);
  const std::uint32_t r0 = at(-half_m.x(), 0.0, z_ridge_m), r1 = at(half_m.x(), 0.0, z_ridge_m);
  add_quad(a, b, r1, r0, material);
  add_quad(cc, d, r0, r1, material);
  add_triangle(b, cc, r1, material);
  add_triangle(d, a, r0, material);
}

void SceneMesh::add_cylinder(double x_m, double y_m, double radius_m, double z_bottom_m, double z_top_m, int sides,
                             std::uint32_t material) {
  std::vector<std::uint32_t> bottom, top;
  for (int k = 0; k < sides; ++k) {
    const double a = 2.0 * kPi * k / sides;
    bottom.push_back(add_vertex(x_m + radius_m * std::cos(a), y_m + radius_m * std::sin(a), z_bottom_m));
    top.push_back(add_vertex(x_m + radius_m * std::cos(a), y_m + radius_m * std::sin(a), z_top_m));
  }
  const std::uint32_t cap = add_vertex(x_m, y_m, z_top_m);
  for (int k = 0; k < sides; ++k) {
    const int n = (k + 1) % sides;
    add_quad(bottom[k], bottom[n], top[n], top[k], material);
    add_triangle(top[k], top[n], cap, material);
  }
}

void SceneMesh::add_ellipsoid(const Eigen::Vector3d& centre_m, const Eigen::Vector3d& radii_m, int rings, int segments,
                              double roughness, std::uint64_t seed, std::uint32_t material, double floor_z_m) {
  SeededRandom random(seed);
  const auto at = [&](double polar, double azimuth) {
    const double scale = 1.0 + roughness * random.uniform(-1.0, 1.0);
    return add_vertex(centre_m.x() + scale * radii_m.x() * std::sin(polar) * std::cos(azimuth),
                      centre_m.y() + scale * radii_m.y() * std::sin(polar) * std::sin(azimuth),
                      std::max(floor_z_m, centre_m.z() + scale * radii_m.z() * std::cos(polar)));
  };
  const std::uint32_t north = add_vertex(centre_m.x(), centre_m.y(), centre_m.z() + radii_m.z());
  const std::uint32_t south = add_vertex(centre_m.x(), centre_m.y(), std::max(floor_z_m, centre_m.z() - radii_m.z()));
  std::vector<std::vector<std::uint32_t>> ring(rings - 1);
  for (int r = 1; r < rings; ++r)
    for (int k = 0; k < segments; ++k) ring[r - 1].push_back(at(kPi * r / rings, 2.0 * kPi * k / segments));
  for (int k = 0; k < segments; ++k) {
    const int n = (k + 1) % segments;
    add_triangle(north, ring.front()[k], ring.front()[n], material);
    add_triangle(south, ring.back()[n], ring.back()[k], material);
    for (int r = 0; r + 1 < rings - 1; ++r) add_quad(ring[r][k], ring[r + 1][k], ring[r + 1][n], ring[r][n], material);
  }
}

void SceneMesh::add_terrain(const Terrain& terrain, double x0_m, double x1_m, double half_width_m, double step_m,
                            std::uint32_t road_material, std::uint32_t verge_material) {
  const double curb = terrain.options().road_half_width_m;
  constexpr double kCurbFace = 1e-3;  // the curb's road-side foot sits 1 mm inside the road
  std::vector<double> ys;
  for (double y = -half_width_m; y <= half_width_m + 1e-9; y += step_m) ys.push_back(y);
  for (double y : {-curb, -curb + kCurbFace, curb - kCurbFace, curb, 0.0}) ys.push_back(y);
  std::sort(ys.begin(), ys.end());
  ys.erase(std::unique(ys.begin(), ys.end(), [](double a, double b) { return std::abs(a - b) < 1e-6; }), ys.end());
  std::vector<double> xs;
  for (double x = x0_m; x < x1_m + step_m; x += step_m) xs.push_back(x);
  const auto first = static_cast<std::uint32_t>(vertices_.size());
  for (double x : xs)
    for (double y : ys) add_vertex(x, y, terrain.height_m(x, y));
  const auto index = [&](std::size_t i, std::size_t j) { return first + static_cast<std::uint32_t>(i * ys.size() + j); };
  for (std::size_t i = 0; i + 1 < xs.size(); ++i) {
    for (std::size_t j = 0; j + 1 < ys.size(); ++j) {
      const double y_mid = 0.5 * (ys[j] + ys[j + 1]);
      const std::uint32_t material = std::abs(y_mid) < curb - kCurbFace ? road_material : verge_material;
      add_quad(index(i, j), index(i + 1, j), index(i + 1, j + 1), index(i, j + 1), material);
    }
  }
}

}  // namespace liraco
