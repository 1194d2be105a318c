#include "liraco/synth/procedural_scene.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "liraco/geometry/rotation.hpp"
#include "liraco/util/seeded_random.hpp"

namespace liraco {
namespace {

constexpr double kSink = 0.1;  // objects reach this far below the ground, so slopes leave no gaps

// Draws sizes from the preset's ranges and places objects on the terrain.
class Placer {
 public:
  Placer(const ScenePreset& preset, SimulatedWorld& world, std::uint64_t seed)
      : preset_(preset), world_(world), random_(seed) {}

  double draw(const std::string& key) {
    const auto& r = preset_.range(key);
    return random_.uniform(r[0], r[1]);
  }
  double uniform(double lo, double hi) { return random_.uniform(lo, hi); }
  bool chance(double p) { return random_.uniform01() < p; }
  std::uint64_t next_seed() { return random_.next_u64(); }

  std::uint32_t material(const std::string& role) {
    const auto it = material_index_.find(role);
    if (it != material_index_.end()) return it->second;
    return material_index_[role] = world_.mesh.add_material(preset_.material(role));
  }
  // A one-off variant of a role's material (facades differ from building to building).
  std::uint32_t material_with(const std::string& role, double lidar_reflectivity, double radar_reflectivity) {
    SurfaceMaterial m = preset_.material(role);
    m.lidar_reflectivity = lidar_reflectivity;
    m.radar_reflectivity = radar_reflectivity;
    return world_.mesh.add_material(m);
  }

  // The lowest ground under a yaw-rotated footprint.
  double base_m(double x, double y, double yaw, Eigen::Vector2d half) const {
    double lowest = world_.terrain.height_m(x, y);
    const double c = std::cos(yaw), s = std::sin(yaw);
    for (double su : {-1.0, 1.0})
      for (double sv : {-1.0, 1.0}) {
        const double u = su * half.x(), v = sv * half.y();
        lowest = std::min(lowest, world_.terrain.height_m(x + c * u - s * v, y + s * u + c * v));
      }
    return lowest;
  }
  double ground_m(double x, double y) const { return world_.terrain.height_m(x, y); }
  SceneMesh& mesh() { return world_.mesh; }

 private:
  const ScenePreset& preset_;
  SimulatedWorld& world_;
  SeededRandom random_;
  std::map<std::string, std::uint32_t> material_index_;
};

enum class VehicleKind { kCar, kVan, kTruck };

double draw_vehicle_length(Placer& p, VehicleKind kind) {
  return kind == VehicleKind::kTruck ? 8.0 : kind == VehicleKind::kVan ? 5.5 : p.uniform(4.0, 4.8);
}

// A vehicle centred at (x, y) with its length along yaw: a body on its wheels (the gap below
// it open) and a tapered cabin; vans and trucks are taller and boxier.
void add_vehicle(Placer& p, double x, double y, double yaw, VehicleKind kind, double length) {
  const double ground = p.ground_m(x, y);
  const std::uint32_t metal = p.material("car");
  const double back_x = -0.2 * std::cos(yaw), back_y = -0.2 * std::sin(yaw);
  if (kind == VehicleKind::kTruck) {
    p.mesh().add_box(x, y, yaw, {length / 2, 1.2}, ground + 0.5, ground + p.uniform(2.8, 3.4), metal);
  } else if (kind == VehicleKind::kVan) {
    p.mesh().add_box(x, y, yaw, {length / 2, 0.98}, ground + 0.3, ground + 1.1, metal);
    p.mesh().add_tapered_box(x + back_x, y + back_y, yaw, {length / 2 - 0.35, 0.98}, {length / 2 - 0.65, 0.9}, ground + 1.1,
                             ground + p.uniform(1.9, 2.6), metal);
  } else {
    p.mesh().add_tapered_box(x, y, yaw, {length / 2, 0.9}, {length / 2 - 0.05, 0.88}, ground + 0.25, ground + 0.9, metal);
    p.mesh().add_tapered_box(x + back_x, y + back_y, yaw, {length * 0.3, 0.85}, {length * 0.18, 0.7}, ground + 0.9,
                             ground + p.uniform(1.4, 1.6), metal);
  }
}

// Vehicles parked along x, bumper to bumper `spacing_key` apart, from x0 to x1.
void add_vehicle_row(Placer& p, double x0, double x1, double y, const std::string& spacing_key, double van_share,
                     double truck_share) {
  for (double x = x0; x < x1;) {
    const double u = p.uniform(0.0, 1.0);
    const VehicleKind kind = u < truck_share ? VehicleKind::kTruck : u < truck_share + van_share ? VehicleKind::kVan : VehicleKind::kCar;
    const double length = draw_vehicle_length(p, kind);
    add_vehicle(p, x + 0.5 * length, y, 0.0, kind, length);
    x += length + p.draw(spacing_key);
  }
}

void add_pole(Placer& p, double x, double y, double height, double radius, const std::string& role) {
  const double base = p.ground_m(x, y) - kSink;
  p.mesh().add_cylinder(x, y, radius, base, base + kSink + height, 8, p.material(role));
}

void add_tree(Placer& p, double x, double y) {
  const double base = p.ground_m(x, y) - kSink;
  const double radius = p.draw("tree.canopy_radius_m"), bottom = p.draw("tree.canopy_bottom_m");
  const double height = p.draw("tree.canopy_height_m");
  const double floor = base + kSink + bottom;  // the crown's pruned underside
  p.mesh().add_cylinder(x, y, 0.15, base, floor + 0.35 * height, 6, p.material("trunk"));
  p.mesh().add_ellipsoid({x, y, floor + 0.35 * height}, {radius, radius * p.uniform(0.8, 1.2), 0.65 * height}, 8, 10, 0.15,
                         p.next_seed(), p.material("canopy"), floor);
}

// A wall-like object along x from x0, `length` long, centred at y, thickness 2 half_y.
void add_strip(Placer& p, double x0, double length, double y, double half_y, double height, std::uint32_t material) {
  const double cx = x0 + 0.5 * length;
  const double base = p.base_m(cx, y, 0.0, {0.5 * length, half_y}) - kSink;
  p.mesh().add_box(cx, y, 0.0, {0.5 * length, half_y}, base, p.ground_m(cx, y) + height, material);
}

void lay_out_street(Placer& p, double x0, double x1) {
  for (double side : {-1.0, 1.0}) {
    for (double x = x0; x < x1;) {  // facades with set-backs
      const double length = p.draw("facade.length_m"), setback = p.draw("facade.setback_m");
      const double depth = p.draw("facade.depth_m"), height = p.draw("facade.height_m");
      const std::uint32_t m = p.material_with("facade", p.draw("facade.lidar_reflectivity"), p.draw("facade.radar_reflectivity"));
      add_strip(p, x, length, side * (setback + 0.5 * depth), 0.5 * depth, height, m);
      x += length + p.draw("facade.gap_m");
    }
    for (double x = x0; x < x1; x += p.draw("pole.spacing_m")) add_pole(p, x, side * p.draw("pole.offset_m"), p.draw("pole.height_m"), 0.12, "pole");
    add_vehicle_row(p, x0, x1, side * p.draw("car.offset_m"), "car.spacing_m", 0.35, 0.15);  // along the curb
    for (double x = x0; x < x1;) {  // hedges and fences: edges near the radar's height
      const double length = p.draw("hedge.length_m");
      const bool hedge = p.chance(0.5);
      add_strip(p, x, length, side * p.draw("hedge.offset_m"), hedge ? 0.5 : 0.05, p.draw("hedge.height_m"),
                p.material(hedge ? "hedge" : "fence"));
      x += length + p.draw("hedge.spacing_m");
    }
    for (double x = x0; x < x1; x += p.draw("tree.spacing_m")) add_tree(p, x, side * p.draw("tree.offset_m"));
  }
}

void lay_out_suburban(Placer& p, double x0, double x1) {
  for (double side : {-1.0, 1.0}) {
    for (double x = x0; x < x1;) {
      const double width = p.draw("house.width_m"), depth = p.draw("house.depth_m");
      const double setback = p.draw("house.setback_m"), wall = p.draw("house.wall_height_m");
      const double cx = x + 0.5 * width, cy = side * (setback + 0.5 * depth);
      const double base = p.base_m(cx, cy, 0.0, {0.5 * width, 0.5 * depth}) - kSink;
      const double eaves = p.ground_m(cx, cy) + wall;
      p.mesh().add_box(cx, cy, 0.0, {0.5 * width, 0.5 * depth}, base, eaves, p.material("facade"));
      p.mesh().add_gable_roof(cx, cy, 0.0, {0.5 * width + 0.3, 0.5 * depth + 0.4}, eaves, eaves + p.draw("house.roof_height_m"),
                              p.material("roof"));
      // The front boundary with a gap for the driveway, and maybe a car on it.
      const double boundary = side * p.draw("boundary.offset_m");
      const double drive_at = x + p.uniform(0.15, 0.6) * width;
      const std::string kind = p.chance(0.4) ? "hedge" : p.chance(0.5) ? "fence" : "wall";
      const double thick = kind == "hedge" ? 0.4 : kind == "fence" ? 0.04 : 0.12;
      const double height = p.draw("boundary.height_m");
      add_strip(p, x, drive_at - x, boundary, thick, height, p.material(kind));
      add_strip(p, drive_at + 3.2, x + width - drive_at - 3.2, boundary, thick, height, p.material(kind));
      if (p.chance(0.6))
        add_vehicle(p, drive_at + 1.6, side * p.draw("driveway.car_offset_m"), kPi / 2, VehicleKind::kCar,
                    draw_vehicle_length(p, VehicleKind::kCar));
      x += width + p.draw("house.gap_m");
    }
    add_vehicle_row(p, x0, x1, side * p.draw("street_car.offset_m"), "street_car.spacing_m", 0.2, 0.0);
    for (double x = x0; x < x1; x += p.draw("light.spacing_m")) add_pole(p, x, side * p.draw("light.offset_m"), p.draw("light.height_m"), 0.1, "pole");
    for (double x = x0; x < x1; x += p.draw("tree.spacing_m")) add_tree(p, x, side * p.draw("tree.offset_m"));
  }
}

void lay_out_parking_lot(Placer& p, double x0, double x1) {
  const double aisle = p.draw("row.aisle_half_width_m"), bay = p.draw("bay.width_m");
  const double occupancy = p.draw("bay.occupancy");
  // Rows of nose-in bays: the aisle's own rows, then back-to-back rows across the next aisle.
  const double row_offsets[] = {aisle + 2.5, aisle + 5.0 + 2 * aisle + 2.5, aisle + 5.0 + 2 * aisle + 7.5};
  for (double side : {-1.0, 1.0}) {
    for (double offset : row_offsets) {
      for (double x = x0; x < x1; x += bay) {
        if (!p.chance(occupancy)) continue;
        const VehicleKind kind = p.chance(0.85) ? VehicleKind::kCar : VehicleKind::kVan;
        add_vehicle(p, x + p.uniform(-0.2, 0.2), side * offset, kPi / 2 + p.uniform(-0.05, 0.05), kind, draw_vehicle_length(p, kind));
      }
    }
    for (double x = x0; x < x1; x += p.draw("light.spacing_m")) add_pole(p, x, side * (aisle + 5.3), p.draw("light.height_m"), 0.15, "pole");
    for (double x = x0; x < x1; x += p.draw("island.spacing_m")) {  // a curbed island with a tree behind the first row
      const double y = side * (aisle + 5.6);
      p.mesh().add_box(x, y, 0.0, {2.0, 0.6}, p.ground_m(x, y) - kSink, p.ground_m(x, y) + 0.15, p.material("curb"));
      add_tree(p, x, y);
    }
  }
  for (double x = x0; x < x1;) {  // the retail building on one side
    const double length = p.uniform(30.0, 80.0), setback = p.draw("building.setback_m");
    add_strip(p, x, length, setback + 10.0, 10.0, p.draw("building.height_m"), p.material("facade"));
    x += length + p.uniform(8.0, 20.0);
  }
  add_strip(p, x0, x1 - x0, -p.draw("fence.offset_m"), 0.03, p.draw("fence.height_m"), p.material("fence"));
}

void lay_out_open_road(Placer& p, double x0, double x1) {
  for (double x = x0; x < x1; x += p.draw("post.spacing_m"))
    add_pole(p, x, (p.chance(0.5) ? -1.0 : 1.0) * p.draw("post.offset_m"), p.draw("post.height_m"), 0.1, "pole");
  for (double x = x0 + p.uniform(0.0, 100.0); x < x1; x += p.draw("rail.spacing_m")) {  // a guard rail on posts
    const double length = p.draw("rail.length_m"), y = (p.chance(0.5) ? -1.0 : 1.0) * p.draw("rail.offset_m");
    const double cx = x + 0.5 * length, ground = p.ground_m(cx, y);
    p.mesh().add_box(cx, y, 0.0, {0.5 * length, 0.03}, ground + 0.45, ground + 0.75, p.material("guard_rail"));
    for (double post = x; post <= x + length; post += 4.0) add_pole(p, post, y + std::copysign(0.1, y), 0.75, 0.06, "guard_rail");
    x += length;
  }
  for (double x = x0; x < x1; x += p.draw("tree.spacing_m")) add_tree(p, x, (p.chance(0.5) ? -1.0 : 1.0) * p.draw("tree.offset_m"));
}

}  // namespace

SimulatedWorld make_world(const ScenePreset& preset, double route_length_m, std::uint64_t seed) {
  SimulatedWorld world{Terrain(preset.terrain), {}};
  Placer placer(preset, world, seed);
  const double x0 = -60.0, x1 = route_length_m + 60.0;
  world.mesh.add_terrain(world.terrain, x0 - 60.0, x1 + 60.0, 60.0, 2.0, placer.material("road"), placer.material("verge"));
  if (preset.layout == "street") lay_out_street(placer, x0, x1);
  else if (preset.layout == "suburban") lay_out_suburban(placer, x0, x1);
  else if (preset.layout == "parking-lot") lay_out_parking_lot(placer, x0, x1);
  else lay_out_open_road(placer, x0, x1);
  return world;
}

}  // namespace liraco
