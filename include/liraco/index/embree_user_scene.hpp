#pragma once
// One Embree device and committed scene holding a single user geometry of `primitives`, and the
// point and ball queries both Embree indexes run (not copyable).
#include <embree3/rtcore.h>

#include "liraco/util/embree_scene_owner.hpp"

namespace liraco {

class EmbreeUserScene {
 public:
  // Builds with RTC_BUILD_QUALITY_HIGH (built once per sweep, queried millions of times); the
  // callbacks receive `user`. Throws std::runtime_error when Embree fails.
  EmbreeUserScene(unsigned primitives, void* user, RTCBoundsFunction bounds, RTCPointQueryFunction on_query);
  EmbreeUserScene(const EmbreeUserScene&) = delete;
  EmbreeUserScene& operator=(const EmbreeUserScene&) = delete;

  // A point query's context, set up once and reused for many points.
  struct Query {
    Query() { rtcInitPointQueryContext(&context); }
    RTCPointQueryContext context;
  };
  // Calls the query callback for every primitive whose box holds the point, with `state`.
  void query(Query& query, double x, double y, double z, void* state) const;
  // The same for every primitive whose box meets the ball of `radius` [m] around the point
  // (enlarged for the float rounding of its centre).
  void query_ball(Query& query, double x, double y, double z, double radius, void* state) const;

 private:
  void run(Query& query, double x, double y, double z, float radius, void* state) const;
  EmbreeSceneOwner owner_;
};

}  // namespace liraco
