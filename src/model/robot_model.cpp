#include "humanoid_mldof/model/robot_model.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>
#include <kdl/tree.hpp>
#include <kdl_parser/kdl_parser.hpp>

#include "humanoid_mldof/common/share_directory.h"

namespace humanoid_mldof {
namespace model {

namespace {

constexpr double kDeg = M_PI / 180.0;

// REP-120 frames (and the head, the paper's preview part) the planner and walker rely on.
const char* const kRequiredFrames[] = {"base_link", "torso",   "head",      "gaze",
                                       "l_sole",    "r_sole",  "l_ankle",   "r_ankle",
                                       "l_wrist",   "r_wrist", "l_gripper", "r_gripper"};

const char* const kLegJointSuffixes[6] = {"hip_yaw_joint", "hip_roll_joint",    "hip_pitch_joint",
                                          "knee_joint",    "ankle_pitch_joint", "ankle_roll_joint"};

Eigen::Isometry3d toEigen(const KDL::Frame& f) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    t.translation()[r] = f.p[r];
    for (int c = 0; c < 3; ++c) t.linear()(r, c) = f.M(r, c);
  }
  return t;
}

Eigen::Isometry3d toEigen(const urdf::Pose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  t.linear() =
      Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z).toRotationMatrix();
  return t;
}

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ModelError(path + ": cannot open the URDF file");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Vertical extent (half height) of a shape whose frame has rotation R.
double halfHeight(const CollisionShape& s, const Eigen::Matrix3d& R) {
  switch (s.type) {
    case CollisionShape::Type::Box:
      return 0.5 * (std::abs(R(2, 0)) * s.size.x() + std::abs(R(2, 1)) * s.size.y() +
                    std::abs(R(2, 2)) * s.size.z());
    case CollisionShape::Type::Cylinder: {
      const double uz = std::abs(R(2, 2));
      return uz * 0.5 * s.size.z() + s.size.x() * std::sqrt(std::max(0.0, 1.0 - uz * uz));
    }
    case CollisionShape::Type::Sphere:
      return s.size.x();
  }
  return 0.0;
}

}  // namespace

struct RobotModel::Segment {
  KDL::Segment kdl;
  int joint = -1;  // index in joints_, -1 for a fixed joint
};

RobotModel::~RobotModel() = default;

const std::array<const char*, 30>& RobotModel::requiredJoints() {
  static const std::array<const char*, 30> names = {
      "r_hip_yaw_joint",       "r_hip_roll_joint",       "r_hip_pitch_joint",
      "r_knee_joint",          "r_ankle_pitch_joint",    "r_ankle_roll_joint",
      "l_hip_yaw_joint",       "l_hip_roll_joint",       "l_hip_pitch_joint",
      "l_knee_joint",          "l_ankle_pitch_joint",    "l_ankle_roll_joint",
      "chest_yaw_joint",       "chest_pitch_joint",      "head_yaw_joint",
      "head_pitch_joint",      "r_shoulder_pitch_joint", "r_shoulder_roll_joint",
      "r_shoulder_yaw_joint",  "r_elbow_joint",          "r_wrist_yaw_joint",
      "r_wrist_pitch_joint",   "r_gripper_joint",        "l_shoulder_pitch_joint",
      "l_shoulder_roll_joint", "l_shoulder_yaw_joint",   "l_elbow_joint",
      "l_wrist_yaw_joint",     "l_wrist_pitch_joint",    "l_gripper_joint"};
  return names;
}

std::string RobotModel::defaultUrdfPath() {
  return common::shareDirectory() + "/urdf/hrp2_class.urdf";
}

std::shared_ptr<const RobotModel> RobotModel::loadDefault() { return loadFile(defaultUrdfPath()); }

std::shared_ptr<const RobotModel> RobotModel::loadFile(const std::string& urdf_path) {
  return loadString(readFile(urdf_path), urdf_path);
}

std::shared_ptr<const RobotModel> RobotModel::loadString(const std::string& urdf_xml,
                                                         const std::string& source) {
  std::shared_ptr<RobotModel> m(new RobotModel());
  m->build(urdf_xml, source);
  return m;
}

void RobotModel::fail(const std::string& what) const { throw ModelError(source_ + ": " + what); }

void RobotModel::build(const std::string& urdf_xml, const std::string& source) {
  source_ = source;
  urdf_xml_ = urdf_xml;
  // urdfdom and kdl_parser report through console_bridge; we report through exceptions.
  console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_NONE);
  urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDF(urdf_xml);
  if (!urdf) fail("not a valid URDF (urdfdom could not parse it)");
  name_ = urdf->getName();
  if (!urdf->getRoot() || urdf->getRoot()->name != "base_link")
    fail("the root link must be base_link (REP-120), found '" +
         (urdf->getRoot() ? urdf->getRoot()->name : std::string()) + "'");
  for (const char* frame : kRequiredFrames)
    if (!urdf->getLink(frame)) fail(std::string("missing link '") + frame + "'");
  readJoints(*urdf);
  readLinks(*urdf);
  buildKinematics(*urdf);
  measureLegs();
}

// Joints: exactly the 30 actuated ones, in HRP-2 order.
void RobotModel::readJoints(const urdf::ModelInterface& urdf) {
  for (const char* name : requiredJoints()) {
    auto j = urdf.getJoint(name);
    if (!j) fail(std::string("missing joint '") + name + "'");
    if (j->type != urdf::Joint::REVOLUTE)
      fail(std::string("joint '") + name + "' must be revolute (with limits)");
    if (!j->limits || !(j->limits->lower < j->limits->upper) || !(j->limits->velocity > 0))
      fail(std::string("joint '") + name + "' needs limits with lower < upper and velocity > 0");
    joint_index_[name] = static_cast<int>(joints_.size());
    joints_.push_back({name, j->child_link_name, j->limits->lower, j->limits->upper,
                       j->limits->velocity, j->limits->effort});
  }
  for (const auto& [name, j] : urdf.joints_)
    if (j->type != urdf::Joint::FIXED && !joint_index_.count(name))
      fail("unexpected actuated joint '" + name + "' (the model has exactly 30)");
}

// Links breadth-first from base_link, so parents precede children.
void RobotModel::readLinks(const urdf::ModelInterface& urdf) {
  std::vector<urdf::LinkConstSharedPtr> queue{urdf.getRoot()};
  for (std::size_t i = 0; i < queue.size(); ++i) {
    const urdf::Link& link = *queue[i];
    LinkInfo info;
    info.name = link.name;
    if (auto p = link.getParent()) info.parent = link_index_.at(p->name);
    if (link.inertial) {
      const auto& in = *link.inertial;
      if (!(in.mass >= 0)) fail("link '" + link.name + "' has a negative mass");
      const Eigen::Isometry3d o = toEigen(in.origin);
      info.mass = in.mass;
      info.com = o.translation();
      Eigen::Matrix3d I;
      I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
      info.inertia = o.linear() * I * o.linear().transpose();
    }
    const int index = static_cast<int>(links_.size());
    link_index_[link.name] = index;
    for (const auto& c : link.collision_array)
      if (c && c->geometry) shapes_.push_back(collisionShape(*c, index, link.name));
    total_mass_ += info.mass;
    links_.push_back(info);
    for (const auto& child : link.child_links) queue.push_back(child);
  }
}

CollisionShape RobotModel::collisionShape(const urdf::Collision& c, int link,
                                          const std::string& link_name) const {
  CollisionShape s;
  s.link = link;
  s.origin = toEigen(c.origin);
  switch (c.geometry->type) {
    case urdf::Geometry::BOX: {
      const auto& d = static_cast<const urdf::Box&>(*c.geometry).dim;
      s.type = CollisionShape::Type::Box;
      s.size = Eigen::Vector3d(d.x, d.y, d.z);
      break;
    }
    case urdf::Geometry::CYLINDER: {
      const auto& g = static_cast<const urdf::Cylinder&>(*c.geometry);
      s.type = CollisionShape::Type::Cylinder;
      s.size = Eigen::Vector3d(g.radius, g.radius, g.length);
      break;
    }
    case urdf::Geometry::SPHERE: {
      const double r = static_cast<const urdf::Sphere&>(*c.geometry).radius;
      s.type = CollisionShape::Type::Sphere;
      s.size = Eigen::Vector3d(r, r, r);
      break;
    }
    default:
      fail("link '" + link_name + "': only box, cylinder and sphere collision shapes");
  }
  if ((s.size.array() <= 0).any())
    fail("link '" + link_name + "': collision shape with a non-positive size");
  return s;
}

// The KDL tree and, per link, the segment (and joint) that connects it to its parent.
void RobotModel::buildKinematics(urdf::ModelInterface& urdf) {
  // KDL cannot hold a root inertia and warns about it; the masses are already read above.
  urdf.root_link_->inertial.reset();
  tree_ = std::make_unique<KDL::Tree>();
  if (!kdl_parser::treeFromUrdfModel(urdf, *tree_)) fail("kdl_parser could not build a tree");
  segments_.resize(links_.size());
  for (std::size_t i = 1; i < links_.size(); ++i) {
    auto seg = std::make_unique<Segment>();
    auto it = tree_->getSegment(links_[i].name);
    if (it == tree_->getSegments().end()) fail("KDL has no segment for '" + links_[i].name + "'");
    seg->kdl = GetTreeElementSegment(it->second);
    const std::string& jn = seg->kdl.getJoint().getName();
    auto ji = joint_index_.find(jn);
    seg->joint = ji == joint_index_.end() ? -1 : ji->second;
    segments_[i] = std::move(seg);
  }
}

// Leg geometry at the zero posture; closed-form IK needs the three hip axes to intersect.
void RobotModel::measureLegs() {
  const LinkPoses zero = forwardKinematics(JointVector::Zero(numJoints()));
  for (Side side : {Side::Right, Side::Left}) {
    const std::string s = side == Side::Left ? "l_" : "r_";
    auto pos = [&](const std::string& link) { return zero[link_index_.at(link)].translation(); };
    const auto j = legJoints(side);
    auto child = [&](int k) { return joints_[j[k]].child_link; };
    LegGeometry& g = legs_[static_cast<int>(side)];
    g.hip = pos(child(0));
    if ((pos(child(1)) - g.hip).norm() > 1e-9 || (pos(child(2)) - g.hip).norm() > 1e-9)
      fail(s + "leg: hip yaw, roll and pitch axes must intersect (closed-form leg IK)");
    g.thigh = (pos(child(3)) - g.hip).norm();
    g.shank = (pos(child(4)) - pos(child(3))).norm();
    g.ankle_height = (pos(child(5)) - pos(s + "sole")).norm();
    if (g.thigh <= 0 || g.shank <= 0) fail(s + "leg: zero-length thigh or shank");
    for (const auto& shape : shapes_)
      if (shape.link == link_index_.at(child(5)) && shape.type == CollisionShape::Type::Box) {
        g.sole_length = shape.size.x();
        g.sole_width = shape.size.y();
      }
    if (g.sole_length <= 0) fail(s + "leg: the ankle link needs a box collision shape (the sole)");
  }
}

std::vector<std::string> RobotModel::jointNames() const {
  std::vector<std::string> names;
  for (const auto& j : joints_) names.push_back(j.name);
  return names;
}

int RobotModel::jointIndex(const std::string& name) const {
  auto it = joint_index_.find(name);
  return it == joint_index_.end() ? -1 : it->second;
}

int RobotModel::linkIndex(const std::string& name) const {
  auto it = link_index_.find(name);
  return it == link_index_.end() ? -1 : it->second;
}

std::array<int, 6> RobotModel::legJoints(Side side) const {
  const std::string s = side == Side::Left ? "l_" : "r_";
  std::array<int, 6> idx{};
  for (int k = 0; k < 6; ++k) idx[k] = joint_index_.at(s + kLegJointSuffixes[k]);
  return idx;
}

bool RobotModel::withinLimits(const JointVector& q, double tolerance) const {
  if (static_cast<std::size_t>(q.size()) != joints_.size()) return false;
  for (std::size_t i = 0; i < joints_.size(); ++i)
    if (!(q[i] >= joints_[i].lower - tolerance && q[i] <= joints_[i].upper + tolerance))
      return false;
  return true;
}

LinkPoses RobotModel::forwardKinematics(const JointVector& q) const {
  if (static_cast<std::size_t>(q.size()) != joints_.size())
    throw ModelError(source_ + ": forwardKinematics needs " + std::to_string(joints_.size()) +
                     " joint positions, got " + std::to_string(q.size()));
  LinkPoses poses(links_.size(), Eigen::Isometry3d::Identity());
  for (std::size_t i = 1; i < links_.size(); ++i) {
    const Segment& seg = *segments_[i];
    const double qi = seg.joint >= 0 ? q[seg.joint] : 0.0;
    poses[i] = poses[links_[i].parent] * toEigen(seg.kdl.pose(qi));
  }
  return poses;
}

Eigen::Vector3d RobotModel::centerOfMass(const LinkPoses& poses) const {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < links_.size(); ++i)
    sum += links_[i].mass * (poses[i] * links_[i].com);
  return sum / total_mass_;
}

Eigen::Vector3d RobotModel::centerOfMass(const JointVector& q) const {
  return centerOfMass(forwardKinematics(q));
}

JointVector RobotModel::halfSitting() const {
  // HRP-2 half-sitting (deg), reference facts; order as requiredJoints().
  static const double deg[30] = {0, 0,  -26, 50, -24, 0, 0, 0,  -26, 50, -24, 0,   0, 0, 0,
                                 0, 15, -10, 0,  -30, 0, 0, 10, 15,  10, 0,   -30, 0, 0, 10};
  JointVector q(30);
  for (int i = 0; i < 30; ++i) q[i] = deg[i] * kDeg;
  return q;
}

double RobotModel::halfSittingWaistHeight() const {
  const LinkPoses p = forwardKinematics(halfSitting());
  return -0.5 * (p[link_index_.at("l_sole")].translation().z() +
                 p[link_index_.at("r_sole")].translation().z());
}

namespace {
// Planar leg with the ankle straight under the hip at distance d: knee from the law of cosines.
struct PlanarLeg {
  double hip_pitch, knee, ankle_pitch;
};
PlanarLeg planarLeg(const LegGeometry& g, double d) {
  const double a = g.thigh, b = g.shank;
  const double c_knee = std::clamp((a * a + b * b - d * d) / (2 * a * b), -1.0, 1.0);
  const double knee = M_PI - std::acos(c_knee);
  const double alpha = std::acos(std::clamp((a * a + d * d - b * b) / (2 * a * d), -1.0, 1.0));
  return {-alpha, knee, -(knee - alpha)};
}
}  // namespace

JointVector RobotModel::standingPosture(double waist_height) const {
  const double lo = minWaistHeight(), hi = maxWaistHeight();
  if (!(waist_height >= lo - 1e-12 && waist_height <= hi + 1e-12)) {
    std::ostringstream msg;
    msg << source_ << ": waist height " << waist_height << " m is outside the model's range [" << lo
        << ", " << hi << "] m";
    throw ModelError(msg.str());
  }
  JointVector q = halfSitting();
  for (Side side : {Side::Right, Side::Left}) {
    const LegGeometry& g = legGeometry(side);
    const PlanarLeg leg = planarLeg(g, waist_height + g.hip.z() - g.ankle_height);
    const auto j = legJoints(side);
    q[j[0]] = 0.0;
    q[j[1]] = 0.0;
    q[j[2]] = leg.hip_pitch;
    q[j[3]] = leg.knee;
    q[j[4]] = leg.ankle_pitch;
    q[j[5]] = 0.0;
  }
  return q;
}

double RobotModel::maxWaistHeight() const {
  double h = 1e9;
  for (const LegGeometry& g : legs_) {
    const double a = g.thigh, b = g.shank;
    const double d = std::sqrt(a * a + b * b + 2 * a * b * std::cos(kMinKneeBend));
    h = std::min(h, d + g.ankle_height - g.hip.z());
  }
  return h;
}

double RobotModel::minWaistHeight() const {
  double h = 0.0;
  for (Side side : {Side::Right, Side::Left}) {
    const LegGeometry& g = legGeometry(side);
    const auto j = legJoints(side);
    auto feasible = [&](double d) {
      const PlanarLeg leg = planarLeg(g, d);
      return leg.hip_pitch >= joints_[j[2]].lower && leg.knee <= joints_[j[3]].upper &&
             leg.ankle_pitch >= joints_[j[4]].lower;
    };
    // Bending deeper shortens d monotonically; bisect for the shortest feasible d.
    double far = std::sqrt(g.thigh * g.thigh + g.shank * g.shank +
                           2 * g.thigh * g.shank * std::cos(kMinKneeBend));
    double near = std::abs(g.thigh - g.shank) + 1e-6;
    if (feasible(near)) far = near;
    for (int it = 0; it < 60 && far - near > 1e-12; ++it) {
      const double mid = 0.5 * (near + far);
      (feasible(mid) ? far : near) = mid;
    }
    h = std::max(h, far + g.ankle_height - g.hip.z());
  }
  return h;
}

double RobotModel::height(const JointVector& q) const {
  const LinkPoses p = forwardKinematics(q);
  double top = -1e9;
  for (const auto& s : shapes_) {
    const Eigen::Isometry3d w = p[s.link] * s.origin;
    top = std::max(top, w.translation().z() + halfHeight(s, w.linear()));
  }
  const double sole = std::min(p[link_index_.at("l_sole")].translation().z(),
                               p[link_index_.at("r_sole")].translation().z());
  return top - sole;
}

}  // namespace model
}  // namespace humanoid_mldof
