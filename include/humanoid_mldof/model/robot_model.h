// The humanoid's kinematic and inertial model, loaded from a URDF with urdfdom and kdl_parser.
// Plain C++: no ROS headers. All units SI, angles in radians (REP-103).
#pragma once

#include <array>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace KDL {
class Tree;
}
namespace urdf {
class ModelInterface;
class Collision;
}  // namespace urdf

namespace humanoid_mldof {
namespace model {

/// Thrown for a missing or malformed URDF, or one that lacks what the model needs.
/// what() names the file and the problem.
class ModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Joint positions of the 30 actuated joints, in RobotModel::jointNames() order.
using JointVector = Eigen::Matrix<double, Eigen::Dynamic, 1>;

enum class Side { Right = 0, Left = 1 };

struct JointInfo {
  std::string name;
  std::string child_link;
  double lower = 0.0;     // [rad]
  double upper = 0.0;     // [rad]
  double velocity = 0.0;  // [rad/s]
  double effort = 0.0;    // [Nm]
};

/// A collision primitive of one link, in the link's frame.
struct CollisionShape {
  enum class Type { Box, Cylinder, Sphere };
  Type type = Type::Box;
  int link = -1;  // index into RobotModel::links()
  // Box: full extents; cylinder: (radius, radius, length); sphere: (r, r, r).
  Eigen::Vector3d size{0, 0, 0};
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  // shape frame in the link frame
};

struct LinkInfo {
  std::string name;
  int parent = -1;                                    // index of the parent link, -1 for base_link
  double mass = 0.0;                                  // [kg]
  Eigen::Vector3d com{0, 0, 0};                       // in the link frame
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  // about the CoM, link-frame axes
};

/// Leg dimensions read off the URDF, as closed-form leg IK needs them.
struct LegGeometry {
  Eigen::Vector3d hip{0, 0, 0};  // hip centre (yaw, roll, pitch axes intersect) in base_link
  double thigh = 0.0;            // hip centre to knee [m]
  double shank = 0.0;            // knee to ankle centre [m]
  double ankle_height = 0.0;     // ankle centre above the sole [m]
  double sole_length = 0.0;      // sole extent along x [m]
  double sole_width = 0.0;       // sole extent along y [m]
};

/// Link poses (in base_link) of one forward-kinematics pass, indexed like RobotModel::links().
using LinkPoses = std::vector<Eigen::Isometry3d, Eigen::aligned_allocator<Eigen::Isometry3d>>;

class RobotModel {
 public:
  /// The 30 actuated joints the model requires, in HRP-2 order: right leg, left leg, chest,
  /// head, right arm, left arm. A URDF with a missing or extra actuated joint is rejected.
  static const std::array<const char*, 30>& requiredJoints();

  /// Loads and validates a URDF file. Throws ModelError naming the file and the problem.
  static std::shared_ptr<const RobotModel> loadFile(const std::string& urdf_path);
  /// Same, from XML text; `source` names it in error messages.
  static std::shared_ptr<const RobotModel> loadString(const std::string& urdf_xml,
                                                      const std::string& source);
  /// The package's own model, urdf/hrp2_class.urdf.
  static std::shared_ptr<const RobotModel> loadDefault();
  static std::string defaultUrdfPath();

  ~RobotModel();
  RobotModel(const RobotModel&) = delete;
  RobotModel& operator=(const RobotModel&) = delete;

  const std::string& name() const { return name_; }
  const std::string& source() const { return source_; }
  const std::string& urdfXml() const { return urdf_xml_; }

  // --- joints -------------------------------------------------------------------------------
  std::size_t numJoints() const { return joints_.size(); }
  const std::vector<JointInfo>& joints() const { return joints_; }
  std::vector<std::string> jointNames() const;
  /// Index in jointNames() order, or -1.
  int jointIndex(const std::string& name) const;
  /// Index of the 6 joints of a leg: hip yaw, hip roll, hip pitch, knee, ankle pitch, ankle roll.
  std::array<int, 6> legJoints(Side side) const;
  bool withinLimits(const JointVector& q, double tolerance = 1e-9) const;

  // --- links --------------------------------------------------------------------------------
  const std::vector<LinkInfo>& links() const { return links_; }
  /// Index in links(), or -1. links()[0] is base_link; parents precede children.
  int linkIndex(const std::string& name) const;
  double totalMass() const { return total_mass_; }
  const std::vector<CollisionShape>& collisionShapes() const { return shapes_; }

  // --- kinematics (KDL) ---------------------------------------------------------------------
  /// Every link's pose in base_link, one pass over the tree. q must have numJoints() entries.
  LinkPoses forwardKinematics(const JointVector& q) const;
  /// Whole-body centre of mass in base_link.
  Eigen::Vector3d centerOfMass(const JointVector& q) const;
  Eigen::Vector3d centerOfMass(const LinkPoses& poses) const;

  // --- postures -----------------------------------------------------------------------------
  /// HRP-2's half-sitting posture (the nominal posture of walking).
  JointVector halfSitting() const;
  /// Height of base_link above the soles at half-sitting [m].
  double halfSittingWaistHeight() const;
  /// Half-sitting upper body, both soles flat on the ground straight under the hips, with the
  /// legs bent so that base_link is `waist_height` above the soles. Throws ModelError when the
  /// height is outside [minWaistHeight(), maxWaistHeight()].
  JointVector standingPosture(double waist_height) const;
  /// Highest waist with the knee still bent by kMinKneeBend (the straight leg is singular).
  double maxWaistHeight() const;
  /// Lowest waist the knee and ankle-pitch limits allow with flat feet.
  double minWaistHeight() const;
  /// Height of the top of the collision geometry above the soles, at posture q [m].
  double height(const JointVector& q) const;

  const LegGeometry& legGeometry(Side side) const { return legs_[static_cast<int>(side)]; }
  /// Shared KDL tree, for solvers that want it directly.
  const KDL::Tree& kdlTree() const { return *tree_; }

  static constexpr double kMinKneeBend = 0.1;  // [rad]

 private:
  RobotModel() = default;
  // Loading, in its steps (each throws ModelError naming the source).
  void build(const std::string& urdf_xml, const std::string& source);
  void readJoints(const urdf::ModelInterface& urdf);
  void readLinks(const urdf::ModelInterface& urdf);
  CollisionShape collisionShape(const urdf::Collision& c, int link,
                                const std::string& link_name) const;
  void buildKinematics(urdf::ModelInterface& urdf);
  void measureLegs();
  [[noreturn]] void fail(const std::string& what) const;

  std::string name_, source_, urdf_xml_;
  std::vector<JointInfo> joints_;
  std::vector<LinkInfo> links_;
  std::vector<CollisionShape> shapes_;
  std::map<std::string, int> joint_index_, link_index_;
  // Per link: the KDL segment connecting it to its parent, and that segment's joint index (or -1).
  struct Segment;
  std::vector<std::unique_ptr<Segment>> segments_;
  std::unique_ptr<KDL::Tree> tree_;
  std::array<LegGeometry, 2> legs_;
  double total_mass_ = 0.0;
};

using RobotModelConstPtr = std::shared_ptr<const RobotModel>;

}  // namespace model
}  // namespace humanoid_mldof
