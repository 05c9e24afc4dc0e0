// The baseline bench_collision compares against: FCL straight on the octree, shape by shape.
#include <limits>
#include <map>
#include <tuple>

#include <fcl/geometry/octree/octree.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include "humanoid_mldof/collision/collision_error.h"
#include "humanoid_mldof/collision/whole_body_checker.h"

namespace humanoid_mldof {
namespace collision {

struct NaiveChecker::Impl {
  std::shared_ptr<fcl::CollisionGeometry<double>> tree_geom;
  std::unique_ptr<fcl::CollisionObject<double>> tree_obj;
  // FCL geometries by (type, half extents): built once, so a query pays for FCL, not for new.
  mutable std::map<std::tuple<int, double, double, double>,
                   std::shared_ptr<fcl::CollisionGeometry<double>>>
      geoms;

  std::shared_ptr<fcl::CollisionGeometry<double>> geometry(const PlacedShape& s) const {
    const auto key = std::make_tuple(static_cast<int>(s.type), s.half.x(), s.half.y(), s.half.z());
    auto it = geoms.find(key);
    if (it != geoms.end()) return it->second;
    std::shared_ptr<fcl::CollisionGeometry<double>> g;
    switch (s.type) {
      case model::CollisionShape::Type::Box:
        g = std::make_shared<fcl::Box<double>>(2.0 * s.half);
        break;
      case model::CollisionShape::Type::Cylinder:
        g = std::make_shared<fcl::Cylinder<double>>(s.half.x(), 2.0 * s.half.z());
        break;
      case model::CollisionShape::Type::Sphere:
        g = std::make_shared<fcl::Sphere<double>>(s.half.x());
        break;
    }
    geoms.emplace(key, g);
    return g;
  }
};

NaiveChecker::NaiveChecker(MapSnapshotConstPtr map) : map_(std::move(map)) {
  if (!map_) throw CollisionError("NaiveChecker: the map snapshot is null");
  impl_ = std::make_unique<Impl>();
  impl_->tree_geom = std::const_pointer_cast<fcl::OcTree<double>>(map_->fclOctree());
  impl_->tree_obj = std::make_unique<fcl::CollisionObject<double>>(impl_->tree_geom);
}

NaiveChecker::~NaiveChecker() = default;

bool NaiveChecker::collides(const PlacedShapes& world_shapes) const {
  const fcl::CollisionRequest<double> request;
  for (const PlacedShape& s : world_shapes) {
    fcl::CollisionObject<double> obj(impl_->geometry(s), s.pose);
    fcl::CollisionResult<double> result;
    fcl::collide(&obj, impl_->tree_obj.get(), request, result);
    if (result.isCollision()) return true;
  }
  return false;
}

double NaiveChecker::distance(const PlacedShapes& world_shapes) const {
  double best = std::numeric_limits<double>::infinity();
  fcl::DistanceRequest<double> request;
  for (const PlacedShape& s : world_shapes) {
    fcl::CollisionObject<double> obj(impl_->geometry(s), s.pose);
    fcl::DistanceResult<double> result;
    fcl::distance(&obj, impl_->tree_obj.get(), request, result);
    best = std::min(best, std::max(0.0, result.min_distance));
  }
  return best;
}

}  // namespace collision
}  // namespace humanoid_mldof
