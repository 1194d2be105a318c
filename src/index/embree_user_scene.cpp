#include "liraco/index/embree_user_scene.hpp"

#include <cmath>

namespace liraco {

EmbreeUserScene::EmbreeUserScene(unsigned primitives, void* user, RTCBoundsFunction bounds, RTCPointQueryFunction on_query) {
  rtcSetSceneBuildQuality(owner_.scene(), RTC_BUILD_QUALITY_HIGH);
  RTCGeometry geometry = rtcNewGeometry(owner_.device(), RTC_GEOMETRY_TYPE_USER);
  rtcSetGeometryBuildQuality(geometry, RTC_BUILD_QUALITY_HIGH);
  rtcSetGeometryUserPrimitiveCount(geometry, primitives);
  rtcSetGeometryUserData(geometry, user);
  rtcSetGeometryBoundsFunction(geometry, bounds, user);
  rtcSetGeometryPointQueryFunction(geometry, on_query);
  owner_.attach_and_commit(geometry, "the occupancy scene's build");
}

void EmbreeUserScene::query(Query& query, double x, double y, double z, void* state) const {
  run(query, x, y, z, 0.0f, state);
}

void EmbreeUserScene::query_ball(Query& query, double x, double y, double z, double radius, void* state) const {
  const double rounding = 1e-6 * (1.0 + std::abs(x) + std::abs(y) + std::abs(z));
  run(query, x, y, z, static_cast<float>((radius + rounding) * (1.0 + 1e-6)), state);
}

void EmbreeUserScene::run(Query& query, double x, double y, double z, float radius, void* state) const {
  RTCPointQuery point{};
  point.x = static_cast<float>(x);
  point.y = static_cast<float>(y);
  point.z = static_cast<float>(z);
  point.radius = radius;
  point.time = 0.0f;
  rtcPointQuery(owner_.scene(), &point, &query.context, nullptr, state);
}

}  // namespace liraco
