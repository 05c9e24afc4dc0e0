// Whole-body collision checking and the paper's collision preview against an OctoMap snapshot.
//
// State → body. A model::BodyState (x, y, θ, waist z, joint overrides) becomes the posture
// robot->standingPosture(z) with the overrides applied; link shapes (the URDF's boxes, cylinders
// and spheres) are placed by forward kinematics with base_link at world (x, y, z) yawed by θ, so
// the soles stand on z = 0. An upper body off half-sitting is placed where the walker puts it:
// base_link shifted horizontally by model::StandingBalance (the whole-body CoM back over the
// feet), the legs bent to keep the soles on the state's stance. isFree() replaces the leg links by
// the StepEnvelope (legs over a whole step, see step_envelope.h) unless
// CheckerOptions::step_envelope is false; voxels within the snapshot's floor band
// (MapOptions::floor_band) are the floor, not obstacles; unknown space is free.
//
// How it is fast. Postures are cached in base_link (the upper body at standingPosture is the
// same for every z, so without overrides no FK runs at all; other postures are cached by their
// exact (z, overrides) value). A query first culls with the world AABB of the whole body against
// the snapshot's sparse grid (free if no occupied 4³ brick touches it: a prefix-sum test over
// chunks, then the occupied-brick bits of the few chunks it touches), then per
// shape, then recursively splits the shape's voxel range at brick boundaries (dropping parts out
// of the shape's reach), and tests the occupied voxels of the last few bricks bit by bit against
// the shape: a voxel centre within r/2 of the (inflated) shape collides, one farther than r·√3/2 is
// free, and only the few in between go to FCL's exact shape-vs-box narrow phase
// (GJKSolver_libccd, the same code fcl::OcTree uses for its leaves). The preview is the same
// query with the part's shapes inflated by D (a voxel "collides" when its distance to the shape is
// ≤ D), never an FCL distance query against the octree.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "humanoid_mldof/collision/map_snapshot.h"
#include "humanoid_mldof/collision/step_envelope.h"
#include "humanoid_mldof/common/body_part.h"
#include "humanoid_mldof/model/body_state.h"
#include "humanoid_mldof/model/robot_model.h"
#include "humanoid_mldof/model/standing_balance.h"

namespace humanoid_mldof {
namespace collision {

/// The body parts that can trigger a DOF level (see common/body_part.h).
using common::BodyPart;
using common::kNumBodyParts;
using common::toString;
/// "head", "torso", "left_hand", "right_hand", "left_elbow", "right_elbow". Throws CollisionError
/// naming an unknown name.
BodyPart bodyPartFromName(const std::string& name);

struct CheckerOptions {
  double preview_distance = 0.2;          // D [m] (paper Table I: 0.2 m around the head)
  bool step_envelope = true;              // isFree: legs replaced by the step envelope
  EnvelopeLimits step_limits;             // the walking generator's per-step limits
  std::size_t posture_cache_size = 1024;  // postures kept per checker (cleared when full)
};

/// One collision primitive placed in some frame (base_link for postures, world for queries).
struct PlacedShape {
  model::CollisionShape::Type type = model::CollisionShape::Type::Box;
  Eigen::Vector3d half{0, 0, 0};  // box: half extents; cylinder: (r, r, half length); sphere: r
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  int link = -1;           // index into RobotModel::links(); -1 for a step-envelope box
  int side = -1;           // envelope boxes: model::Side; else -1
  std::uint8_t parts = 0;  // bit (1 << BodyPart) for each part the shape belongs to
};
using PlacedShapes = std::vector<PlacedShape, Eigen::aligned_allocator<PlacedShape>>;

/// World-frame AABB of a placed shape.
void shapeAabb(const PlacedShape& s, Eigen::Vector3d* lo, Eigen::Vector3d* hi);
/// Largest horizontal distance of a point of the shapes' AABBs from the vertical axis through
/// (x, y): the lever arm of a turn about that axis.
double horizontalReach(const PlacedShapes& shapes, double x, double y);
/// horizontalReach, and the AABB of all the shapes (their AABBs' union) from the same pass.
double horizontalReach(const PlacedShapes& shapes, double x, double y, Eigen::Vector3d* lo,
                       Eigen::Vector3d* hi);

class WholeBodyChecker {  // one per thread: the caches and counters are not synchronised
 public:
  /// Throws CollisionError for a null robot or map, D < 0 or NaN, bad step limits.
  WholeBodyChecker(model::RobotModelConstPtr robot, MapSnapshotConstPtr map,
                   CheckerOptions options = {});
  ~WholeBodyChecker();

  /// Whole body free of every occupied voxel, as walking will really use it for a motion of
  /// `kind` at s: unless step_envelope is false, the legs are the kind's step envelope and the
  /// upper-body shapes are grown by the kind's sway (step_limits.sway: lateral and fore-aft in
  /// the robot frame, and yaw; the body sways with the CoM while walking). Any covers every
  /// motion. Counts one collision check. Throws CollisionError for a non-finite state, a waist
  /// height outside the robot's range or an override index out of range.
  /// With clearance > 0: no occupied voxel within `clearance` of those shapes either (motion
  /// checks use it to cover the gap between their sub-steps).
  bool isFree(const model::BodyState& s, double clearance = 0.0, MotionKind kind = MotionKind::Any);
  /// Is an occupied voxel within D of body part p (at the exact posture)? Counts one preview.
  bool previewFires(const model::BodyState& s, BodyPart p);
  /// The same with another preview distance [m] (a level's own D).
  bool previewFires(const model::BodyState& s, BodyPart p, double distance);
  /// The exact posture at one instant (walking generator's frames): world pose of base_link and
  /// all 30 joints. Returns the name of the first colliding link, or empty if free. Counts one
  /// collision check.
  std::string firstCollidingLink(const Eigen::Isometry3d& base_in_world,
                                 const model::JointVector& q);

  /// The shapes isFree() tests first (envelope boxes and sway included when enabled; swayed
  /// shapes as boxes), in the world: a superset of the body isFree() accepts.
  PlacedShapes worldShapes(const model::BodyState& s, MotionKind kind = MotionKind::Any);
  /// Same into `out` (cleared first), so hot loops reuse one buffer.
  void worldShapes(const model::BodyState& s, PlacedShapes* out, MotionKind kind = MotionKind::Any);
  /// The exact-posture shapes of the state (no envelope), in the world.
  PlacedShapes exactWorldShapes(const model::BodyState& s);
  /// Same for an arbitrary base pose and posture.
  PlacedShapes exactWorldShapes(const Eigen::Isometry3d& base_in_world,
                                const model::JointVector& q) const;

  /// Low level: does any occupied voxel lie within `inflation` of any of these world shapes?
  bool anyOccupiedNear(const PlacedShapes& world_shapes, double inflation) const;

  /// Shape queries answered by FCL's octree because the map is too large for the grid
  /// (MapSnapshot::usesFallback(); 0 otherwise).
  std::uint64_t fallbackQueries() const { return fallback_queries_; }
  std::uint64_t collisionChecks() const { return collision_checks_; }
  std::uint64_t previewChecks() const { return preview_checks_; }
  void resetCounters() { collision_checks_ = preview_checks_ = 0; }

  const CheckerOptions& options() const { return options_; }
  const MapSnapshot& map() const { return *map_; }
  MapSnapshotConstPtr mapPtr() const { return map_; }
  /// Switch to another snapshot (e.g. MapStore::current() before a new plan).
  void setMap(MapSnapshotConstPtr map);
  const model::RobotModel& robot() const { return *robot_; }
  const StepEnvelope& stepEnvelope() const { return *envelope_; }

 private:
  struct Posture;
  struct SwayedSet;
  const Posture& posture(const model::BodyState& s, bool envelope);
  /// The posture's shapes grown by the kind's sway (as isFree tests them), built once per
  /// posture and kind: the sway is fixed per checker, the shapes are in base_link.
  const SwayedSet& swayed(const Posture& p, MotionKind kind) const;
  bool shapeHits(const PlacedShape& s, double inflation) const;
  void validate(const model::BodyState& s) const;

  model::RobotModelConstPtr robot_;
  MapSnapshotConstPtr map_;
  CheckerOptions options_;
  std::shared_ptr<const StepEnvelope> envelope_;
  std::vector<std::uint8_t> link_parts_;
  std::unique_ptr<Posture> nominal_upper_;  // standing upper body, no overrides, no legs
  std::map<std::vector<double>, std::unique_ptr<Posture>> cache_;
  std::unique_ptr<Posture> scratch_;
  std::vector<double> key_;
  std::vector<bool> leg_joint_;  // per joint: moves a leg link
  model::JointVector half_sitting_;
  std::unique_ptr<model::StandingBalance> balance_;
  std::uint64_t collision_checks_ = 0;
  std::uint64_t preview_checks_ = 0;
  mutable std::uint64_t fallback_queries_ = 0;
  mutable std::size_t near_hint_ = 0;  // anyOccupiedNear: the shape that hit last
  std::size_t free_hint_ = 0;          // isFree: the shape that collided last (0, 1: envelope)
  double min_waist_ = 0.0, max_waist_ = 0.0;
  struct Fcl;
  std::unique_ptr<Fcl> fcl_;
};

/// The naïve baseline of bench_collision: every shape collided with the fcl::OcTree directly (no
/// broadphase, no culling), and the preview as an FCL distance query against the octree.
class NaiveChecker {
 public:
  explicit NaiveChecker(MapSnapshotConstPtr map);
  ~NaiveChecker();
  bool collides(const PlacedShapes& world_shapes) const;
  /// Minimum FCL distance from the shapes to the octree (0 when colliding).
  double distance(const PlacedShapes& world_shapes) const;

 private:
  MapSnapshotConstPtr map_;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace collision
}  // namespace humanoid_mldof
