#pragma once
// The simulated world as one triangle soup (world frame: z up), each triangle tagged with the
// surface it belongs to; built by the procedural scenes and ray-cast by SceneRayCaster.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "liraco/synth/terrain.hpp"

namespace liraco {

struct SurfaceMaterial {
  std::string name;
  double lidar_reflectivity = 0.5;  // 0..1
  double radar_reflectivity = 0.8;  // 0..1, at normal incidence
  // 0: smooth (metal, glass, flat walls: strong at normal incidence, falling off fast, little
  // speckle); 1: diffuse (vegetation, grass: Lambertian, fully developed speckle).
  double radar_roughness = 0.3;
};

class SceneMesh {
 public:
  // Adds a material and returns its index.
  std::uint32_t add_material(const SurfaceMaterial& material);

  // A box standing on z_bottom..z_top, centred at (x, y), rotated by yaw about z; half extents
  // along its own x and y at its bottom and, tapering linearly, at its top (equal for a box; a
  // smaller top makes a car's cabin or a roof).
  void add_tapered_box(double x_m, double y_m, double yaw_rad, Eigen::Vector2d bottom_half_m, Eigen::Vector2d top_half_m,
                       double z_bottom_m, double z_top_m, std::uint32_t material);
  void add_box(double x_m, double y_m, double yaw_rad, Eigen::Vector2d half_m, double z_bottom_m, double z_top_m,
               std::uint32_t material) {
    add_tapered_box(x_m, y_m, yaw_rad, half_m, half_m, z_bottom_m, z_top_m, material);
  }
  // A gable roof over a yaw-rotated footprint: eaves at z_eaves, ridge along the local x axis.
  void add_gable_roof(double x_m, double y_m, double yaw_rad, Eigen::Vector2d half_m, double z_eaves_m,
                      double z_ridge_m, std::uint32_t material);
  // A vertical cylinder with `sides` faces and a top cap.
  void add_cylinder(double x_m, double y_m, double radius_m, double z_bottom_m, double z_top_m, int sides,
                    std::uint32_t material);
  // A closed ellipsoid (tree canopy) of `rings` x `segments` facets, its vertices moved radially
  // by up to `roughness` of the radius with the given seed (foliage is not smooth), and none
  // below floor_z_m (a street tree's crown is pruned flat underneath to clear traffic).
  void add_ellipsoid(const Eigen::Vector3d& centre_m, const Eigen::Vector3d& radii_m, int rings, int segments,
                     double roughness, std::uint64_t seed, std::uint32_t material, double floor_z_m = -1e9);
  // The ground over x0..x1, |y| <= half_width, sampled every step_m (and on both sides of each
  // curb, so curbs are vertical faces): road material between the curbs, verge beyond.
  void add_terrain(const Terrain& terrain, double x0_m, double x1_m, double half_width_m, double step_m,
                   std::uint32_t road_material, std::uint32_t verge_material);

  const std::vector<Eigen::Vector3f>& vertices() const { return vertices_; }
  const std::vector<std::array<std::uint32_t, 3>>& triangles() const { return triangles_; }
  const std::vector<std::uint32_t>& triangle_material() const { return triangle_material_; }
  const std::vector<SurfaceMaterial>& materials() const { return materials_; }

 private:
  std::uint32_t add_vertex(double x, double y, double z);
  void add_triangle(std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t material);
  void add_quad(std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d, std::uint32_t material);

  std::vector<Eigen::Vector3f> vertices_;
  std::vector<std::array<std::uint32_t, 3>> triangles_;
  std::vector<std::uint32_t> triangle_material_;
  std::vector<SurfaceMaterial> materials_;
};

}  // namespace liraco
