// walk: replay a plan (or a commands file) through the walking pattern generator, offline.
//
//   walk (--plan-json FILE | --commands FILE) [--scenario FILE] [--config walking.yaml]
//        [--json] [--csv OUT.csv] [--png OUT.png] [--repeat N]
//
// --plan-json reads what `plan --json` prints: "commands" ([{type: move, dx, dy, dtheta[rad], dz?}
// | {type: waist, dz} | {type: joints, joints: {name: rad}}]) and "path"[0] (start x, y,
// theta[rad], z = waist height).
// --commands reads a YAML (or JSON) file: either a list of commands or a map
//   start: {x: 0, y: 0, theta_deg: 0, z: 0.649}   # optional; default: the scenario's start (or
//                                                 # the origin) at the half-sitting waist height
//   commands:
//     - {type: move, dx: 0.5, dy: 0.0, dtheta_deg: 10}   # or dtheta: <rad>; dz: <m> changes
//                                                       # the waist height while walking
//     - {type: waist, dz: -0.1}
//     - {type: joints, joints_deg: {l_shoulder_roll_joint: 5, r_shoulder_roll_joint: -5}}
//                                  # or joints: {<name>: <rad>}: ABSOLUTE upper-body targets
// --scenario: the executed motion is collision-checked frame by frame against its map.
// Plain C++ (no ROS master needed). Exit code 0 on success, 1 on any error (named on stderr).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>
#include <nlohmann/json.hpp>

#include "cli_args.h"
#include "humanoid_mldof/collision/map_snapshot.h"
#include "humanoid_mldof/collision/whole_body_checker.h"
#include "humanoid_mldof/common/angles.h"
#include "humanoid_mldof/common/statistics.h"
#include "humanoid_mldof/common/yaml_reader.h"
#include "humanoid_mldof/model/robot_model.h"
#include "humanoid_mldof/planning/plan_json.h"
#include "humanoid_mldof/viz/canvas.h"
#include "humanoid_mldof/walking/motion_check.h"
#include "humanoid_mldof/walking/multibody_zmp.h"
#include "humanoid_mldof/walking/pattern_generator.h"
#include "humanoid_mldof/walking/walking_config.h"
#include "humanoid_mldof/walking/walking_error.h"
#include "humanoid_mldof/world/scenario.h"

namespace hm = humanoid_mldof;
namespace hw = humanoid_mldof::walking;
using nlohmann::json;

namespace {

const char* kUsage =
    "usage: walk (--plan-json FILE | --commands FILE) [--scenario FILE] [--config FILE]\n"
    "            [--json] [--csv OUT.csv] [--png OUT.png] [--repeat N]\n";

struct Options {
  std::string plan_json, commands, scenario, config, csv, png;
  bool json = false;
  int repeat = 1;
};

Options parseArgs(hm::tools::Args& args) {
  Options o;
  while (args.next()) {
    if (args.is("--plan-json"))
      o.plan_json = args.value("FILE");
    else if (args.is("--commands"))
      o.commands = args.value("FILE");
    else if (args.is("--scenario"))
      o.scenario = args.value("FILE");
    else if (args.is("--config"))
      o.config = args.value("FILE");
    else if (args.is("--csv"))
      o.csv = args.value("FILE");
    else if (args.is("--png"))
      o.png = args.value("FILE");
    else if (args.is("--repeat"))
      o.repeat = static_cast<int>(args.integer(1, 1000));
    else if (args.is("--json"))
      o.json = true;
    else
      args.unknown();
  }
  if (o.plan_json.empty() == o.commands.empty())
    throw hm::tools::UsageError("give exactly one of --plan-json FILE and --commands FILE");
  return o;
}

struct Input {
  hw::WalkCommands commands;
  hw::SolePose start;
  std::optional<double> start_waist;  // none: half-sitting
  bool has_start = false;
};

Input readPlanJson(const std::string& path) {
  const hm::planning::PlanResult plan =
      hm::planning::readPlanJson(hm::common::readTextFile(path, "file"), path);
  if (!plan.solved)
    throw std::runtime_error(path + ": the plan was not solved (" +
                             (plan.error.empty() ? "no reason given" : plan.error) + ")");
  if (plan.path.empty())
    throw std::runtime_error(path + ": missing non-empty array 'path' (path[0] is the start)");
  Input in;
  const hm::planning::PathState& p0 = plan.path.front();
  in.start = {p0.x, p0.y, p0.theta};
  in.start_waist = p0.z;
  in.has_start = true;
  in.commands = plan.commands;
  return in;
}

// The --commands file goes through the YAML layer: unknown or repeated keys and non-finite numbers
// are errors naming the key path and line.
using hm::common::YamlReader;

void readStart(const YamlReader& r, const YAML::Node& s, Input* in) {
  r.checkKeys(s, "start", {"x", "y", "theta_deg", "z"});
  auto num = [&](const char* k) {
    return r.number(r.required(s, "start", k), "start." + std::string(k));
  };
  in->start = {num("x"), num("y"), num("theta_deg") * hm::common::kDegToRad};
  if (r.optional(s, "start", "z").IsDefined()) in->start_waist = num("z");
  in->has_start = true;
}

hw::WalkCommand readCommand(const YamlReader& r, const YAML::Node& c, const std::string& key) {
  if (!c.IsMap()) r.fail(key, "expected a map with 'type'", c);
  const std::string type = r.string(r.required(c, key, "type"), YamlReader::join(key, "type"));
  if (type == "move") {
    r.checkKeys(c, key, {"type", "dx", "dy", "dtheta", "dtheta_deg", "dz"});
    const bool deg = r.optional(c, key, "dtheta_deg").IsDefined();
    if (deg && r.optional(c, key, "dtheta").IsDefined())
      r.fail(key, "give dtheta [rad] or dtheta_deg, not both", c);
    const double dx = r.number(c, key, "dx", 0.0);
    const double dy = r.number(c, key, "dy", 0.0);
    const double dtheta = deg ? r.number(c, key, "dtheta_deg", 0.0) * hm::common::kDegToRad
                              : r.number(c, key, "dtheta", 0.0);
    return hw::WalkCommand::move(dx, dy, dtheta, r.number(c, key, "dz", 0.0));
  }
  if (type == "waist") {
    r.checkKeys(c, key, {"type", "dz"});
    return hw::WalkCommand::waist(r.number(r.required(c, key, "dz"), YamlReader::join(key, "dz")));
  }
  if (type == "joints") {
    r.checkKeys(c, key, {"type", "joints", "joints_deg"});
    const bool deg = r.optional(c, key, "joints_deg").IsDefined();
    if (deg == r.optional(c, key, "joints").IsDefined())
      r.fail(key, "give joints [rad] or joints_deg, exactly one", c);
    const std::string jkey = YamlReader::join(key, deg ? "joints_deg" : "joints");
    const YAML::Node j = c[deg ? "joints_deg" : "joints"];
    if (!j.IsMap()) r.fail(jkey, "expected a map {joint name: position}", j);
    std::vector<std::pair<std::string, double>> targets;
    for (const auto& kv : j) {
      const std::string name = kv.first.as<std::string>();
      for (const auto& t : targets)
        if (t.first == name) r.fail(YamlReader::join(jkey, name), "joint named twice", kv.second);
      const double v = r.number(kv.second, YamlReader::join(jkey, name));
      targets.emplace_back(name, deg ? v * hm::common::kDegToRad : v);
    }
    return hw::WalkCommand::jointTargets(std::move(targets));
  }
  r.fail(YamlReader::join(key, "type"), "unknown type '" + type + "' (move, waist or joints)",
         c["type"]);
}

Input readCommandsFile(const std::string& path) {
  const YamlReader r(path);
  const YAML::Node root =
      r.load(hm::common::readTextFile(path, "file"), "commands file", /*allow_empty=*/true);
  Input in;
  if (root.IsNull()) return in;  // an empty file: no commands
  // reset(), not operator=: assigning a YAML::Node overwrites the node it refers to (here
  // root), which lost the start.
  YAML::Node list;
  list.reset(root);
  if (root.IsMap()) {
    r.checkKeys(root, "", {"start", "commands"});
    list.reset(r.required(root, "", "commands"));
    if (!list.IsSequence()) r.fail("commands", "expected a list", list);
    const YAML::Node start = r.optional(root, "", "start");
    if (start.IsDefined()) readStart(r, start, &in);
  } else if (!root.IsSequence()) {
    r.fail("", "expected a list of commands or a map with 'commands'", root);
  }
  for (std::size_t i = 0; i < list.size(); ++i)
    in.commands.push_back(readCommand(r, list[i], YamlReader::index("commands", i)));
  return in;
}

// start * commands, composed directly (independent of the footstep planner).
hw::SolePose composeCommands(const hw::SolePose& start, const hw::WalkCommands& cmds) {
  Eigen::Isometry2d t = Eigen::Translation2d(start.x, start.y) * Eigen::Rotation2Dd(start.yaw);
  for (const auto& c : cmds)
    if (c.type == hw::WalkCommand::Type::Move)
      t = t * (Eigen::Translation2d(c.dx, c.dy) * Eigen::Rotation2Dd(c.dtheta));
  return {t.translation().x(), t.translation().y(), Eigen::Rotation2Dd(t.linear()).angle()};
}

void writeCsv(const std::string& path, const hw::WalkMotion& mo) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw std::runtime_error(path + ": cannot write the CSV file");
  std::fputs(
      "t,base_x,base_y,base_z,base_yaw,com_x,com_y,com_z,zmp_x,zmp_y,zmp_ref_x,zmp_ref_y,support,"
      "l_sole_x,l_sole_y,l_sole_yaw,r_sole_x,r_sole_y,r_sole_yaw",
      f);
  for (const auto& n : mo.joint_names) std::fprintf(f, ",%s", n.c_str());
  std::fputc('\n', f);
  for (std::size_t k = 0; k < mo.size(); ++k) {
    const auto& fr = mo.frames[k];
    const Eigen::Vector3d b = fr.base.translation();
    const double yaw = std::atan2(fr.base.linear()(1, 0), fr.base.linear()(0, 0));
    std::fprintf(f, "%.3f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%c", fr.t, b.x(),
                 b.y(), b.z(), yaw, fr.com.x(), fr.com.y(), fr.com.z(), fr.zmp.x(), fr.zmp.y(),
                 fr.zmp_ref.x(), fr.zmp_ref.y(), hw::supportLetter(fr.support));
    std::fprintf(f, ",%.6f,%.6f,%.6f,%.6f,%.6f,%.6f", fr.left.x, fr.left.y, fr.left.yaw, fr.right.x,
                 fr.right.y, fr.right.yaw);
    for (Eigen::Index j = 0; j < mo.q.rows(); ++j) std::fprintf(f, ",%.6f", mo.q(j, k));
    std::fputc('\n', f);
  }
  if (std::fclose(f) != 0) throw std::runtime_error(path + ": error writing the CSV file");
}

void writePng(const std::string& path, const hw::WalkResult& r,
              const std::vector<Eigen::Vector2d>& mb_zmp, const hm::model::RobotModel& m,
              const std::optional<hm::world::Scenario>& scenario,
              const std::optional<hw::MotionCollision>& hit) {
  namespace viz = hm::viz;
  const hw::WalkMotion& mo = r.motion;
  viz::Canvas canvas(1400, 1000);
  canvas.setTitle("walk: CoM, ZMP and support polygons");
  viz::Panel& top = canvas.addPanel(0.0, 0.0, 0.55, 1.0);
  viz::Panel& px = canvas.addPanel(0.55, 0.0, 0.45, 0.5);
  viz::Panel& py = canvas.addPanel(0.55, 0.5, 0.45, 0.5);
  top.setTitle("from above (odom)");
  top.setXLabel("x [m]");
  top.setYLabel("y [m]");
  top.setEqualAspect();
  const auto& g = m.legGeometry(hm::model::Side::Left);
  const viz::Point2 sole(g.sole_length, g.sole_width);
  if (scenario) {
    for (const auto& b : scenario->obstacles)
      top.rotatedRect({b.center.x(), b.center.y()}, {b.size.x(), b.size.y()}, b.yaw,
                      viz::Color::gray().withAlpha(0.3), viz::Color::gray(), 1.0);
    if (!scenario->obstacles.empty()) top.legend("obstacle (footprint)", viz::Color::gray());
  }
  // Every sole placement: the start feet and each landing.
  auto drawSole = [&](const hw::SolePose& p, viz::Color c) {
    top.rotatedRect({p.x, p.y}, sole, p.yaw, c.withAlpha(0.15), c, 1.0);
  };
  drawSole(r.plan.start_left, viz::Color::blue());
  drawSole(r.plan.start_right, viz::Color::red());
  for (const auto& s : r.plan.footsteps)
    drawSole(s.to, s.swing == hm::model::Side::Left ? viz::Color::blue() : viz::Color::red());
  viz::Points2 com, zmp_ref, zmp_cart, zmp_mb;
  for (std::size_t k = 0; k < mo.size(); ++k) {
    com.emplace_back(mo.frames[k].com.x(), mo.frames[k].com.y());
    zmp_ref.emplace_back(mo.frames[k].zmp_ref);
    zmp_cart.emplace_back(mo.frames[k].zmp);
    zmp_mb.emplace_back(mb_zmp[k]);
  }
  const viz::Color c_com = viz::Color::black(), c_ref = viz::Color::green(),
                   c_cart = viz::Color::orange(), c_mb = viz::palette(4);
  top.polyline(zmp_ref, c_ref, 1.5);
  top.polyline(zmp_mb, c_mb, 1.0);
  top.polyline(zmp_cart, c_cart, 1.0);
  top.polyline(com, c_com, 2.0);
  if (hit) {
    const Eigen::Vector3d b = mo.frames[hit->frame].base.translation();
    top.points({viz::Point2(b.x(), b.y())}, viz::Color::red(), 6.0);
    top.text(b.x(), b.y(), "  collision: " + hit->link, viz::Color::red(), 12.0);
  }
  top.legend("CoM", c_com, viz::Marker::Line);
  top.legend("ZMP reference", c_ref, viz::Marker::Line);
  top.legend("ZMP cart-table", c_cart, viz::Marker::Line);
  top.legend("ZMP multibody", c_mb, viz::Marker::Line);
  top.legend("left sole", viz::Color::blue());
  top.legend("right sole", viz::Color::red());

  for (int axis = 0; axis < 2; ++axis) {
    viz::Panel& p = axis == 0 ? px : py;
    p.setTitle(axis == 0 ? "x against time" : "y against time");
    p.setXLabel("t [s]");
    p.setYLabel(axis == 0 ? "x [m]" : "y [m]");
    viz::Points2 a, b, c, d;
    for (std::size_t k = 0; k < mo.size(); ++k) {
      const double t = mo.frames[k].t;
      a.emplace_back(t, mo.frames[k].com[axis]);
      b.emplace_back(t, mo.frames[k].zmp_ref[axis]);
      c.emplace_back(t, mo.frames[k].zmp[axis]);
      d.emplace_back(t, mb_zmp[k][axis]);
    }
    p.polyline(b, c_ref, 1.5);
    p.polyline(d, c_mb, 1.0);
    p.polyline(c, c_cart, 1.0);
    p.polyline(a, c_com, 2.0);
    p.legend("CoM", c_com, viz::Marker::Line);
    p.legend("ZMP ref", c_ref, viz::Marker::Line);
    p.legend("ZMP cart", c_cart, viz::Marker::Line);
    p.legend("ZMP multibody", c_mb, viz::Marker::Line);
  }
  canvas.save(path);
}

// --repeat N: the same generation N times in this process (a node that generates walk after
// walk reuses its memory and gain cache); the reported generation time is then the median. The
// first run pays for fresh memory pages and the Riccati solutions.
struct Generation {
  hw::WalkResult result;
  double time_s = 0;  // median over the repeats
  double first_s = 0, first_plan_s = 0, first_com_s = 0, first_joints_s = 0;
  std::size_t gain_sets = 0;
};

// Generation = footsteps + preview-control CoM (incl. the Riccati solutions) + whole-body motion.
Generation generate(const Input& in, double waist, const hm::model::RobotModelConstPtr& robot,
                    const hw::WalkingConfig& config, int repeat, const std::string& source) {
  const hw::PatternGenerator generator(robot, config);
  hw::PreviewGainCache gains(config);
  using Clock = std::chrono::steady_clock;
  auto seconds = [](Clock::time_point a, Clock::time_point b) {
    return std::chrono::duration<double>(b - a).count();
  };
  Generation g;
  std::vector<double> times;
  for (int rep = 0; rep < repeat; ++rep) {
    hw::WalkResult& r = g.result;
    r = hw::WalkResult();
    const auto t0 = Clock::now();
    try {
      r.plan = hw::planFootsteps(in.commands, in.start, waist, *robot, config);
    } catch (const hw::WalkingError& e) {
      throw std::runtime_error(source + ": " + e.what());
    }
    const auto t1 = Clock::now();
    r.com = hw::generateCoM(r.plan, *robot, config, &gains);
    const auto t2 = Clock::now();
    r.motion = generator.generate(r.plan, r.com);
    const auto t3 = Clock::now();
    times.push_back(seconds(t0, t3));
    if (rep == 0) {
      g.first_plan_s = seconds(t0, t1);
      g.first_com_s = seconds(t1, t2);
      g.first_joints_s = seconds(t2, t3);
      g.first_s = times[0];
    }
  }
  g.time_s = hm::common::median(times);
  g.gain_sets = gains.size();
  return g;
}

// What the executed motion is checked for: balance, arrival, limits and the map.
struct Report {
  std::vector<Eigen::Vector2d> multibody_zmp;
  double min_margin = std::numeric_limits<double>::infinity(), min_margin_t = 0.0;
  double pose_err = 0, yaw_err = 0, vel_ratio = 0, zmp_err = 0;
  std::optional<hw::MotionCollision> hit;
};

// Multibody ZMP against the support polygon of each tick.
void supportMargin(const hw::WalkMotion& mo, const hm::model::RobotModel& robot, Report* rep) {
  rep->multibody_zmp = hw::multibodyZmp(robot, mo);
  for (std::size_t k = 0; k < mo.size(); ++k) {
    const auto& f = mo.frames[k];
    const double d = hw::supportPolygon(f.support, f.l_sole, f.r_sole, robot)
                         .signedMargin(rep->multibody_zmp[k]);
    if (d < rep->min_margin) {
      rep->min_margin = d;
      rep->min_margin_t = f.t;
    }
  }
}

Report evaluate(const Input& in, const hw::WalkResult& r,
                const hm::model::RobotModelConstPtr& robot,
                const std::optional<hm::world::Scenario>& scenario) {
  const hw::WalkMotion& mo = r.motion;
  Report rep;
  supportMargin(mo, *robot, &rep);
  const hw::SolePose goal = composeCommands(in.start, in.commands);
  const hw::SolePose fin = hw::midPose(mo.frames.back().left, mo.frames.back().right);
  rep.pose_err = std::hypot(fin.x - goal.x, fin.y - goal.y);
  rep.yaw_err = std::fabs(hw::wrapAngle(fin.yaw - goal.yaw));
  if (scenario) {
    auto tree = hm::world::buildOctree(*scenario);
    hm::collision::WholeBodyChecker checker(
        robot, hm::collision::MapSnapshot::create(tree, {scenario->floor_band}));
    rep.hit = hw::checkMotion(checker, mo);
  }
  rep.vel_ratio = mo.maxJointVelocityRatio(*robot);
  rep.zmp_err = r.com.maxZmpTrackingError();
  return rep;
}

void printJson(const Generation& g, const Report& rep) {
  const hw::WalkMotion& mo = g.result.motion;
  json j;
  j["frames"] = mo.size();
  j["duration_s"] = mo.duration();
  j["generation_time_s"] = g.time_s;
  j["steps"] = g.result.plan.footsteps.size();
  j["max_zmp_tracking_error_m"] = rep.zmp_err;
  j["min_zmp_support_margin_m"] = rep.min_margin;
  j["joint_limit_violations"] = mo.joint_limit_violations;
  j["max_joint_velocity_ratio"] = rep.vel_ratio;
  j["final_pose_error_m"] = rep.pose_err;
  j["final_yaw_error_rad"] = rep.yaw_err;
  j["collision"] =
      rep.hit ? json{{"time_s", rep.hit->time_s}, {"link", rep.hit->link}} : json(nullptr);
  std::cout << j.dump() << std::endl;
}

void printText(const Generation& g, const Report& rep, int repeat, bool checked) {
  const hw::WalkMotion& mo = g.result.motion;
  std::printf("frames                    %zu (dt %.3f s)\n", mo.size(), mo.dt);
  std::printf("duration                  %.3f s\n", mo.duration());
  std::printf("generation time           %.2f ms (%.0fx real time)%s\n", g.time_s * 1e3,
              g.time_s > 0 ? mo.duration() / g.time_s : 0.0,
              repeat > 1 ? ", median of --repeat runs" : "");
  std::printf(
      "  first run                 %.2f ms: footsteps %.2f ms, CoM %.2f ms (%zu gain sets), "
      "joints %.2f ms\n",
      g.first_s * 1e3, g.first_plan_s * 1e3, g.first_com_s * 1e3, g.gain_sets,
      g.first_joints_s * 1e3);
  std::printf("steps                     %zu\n", g.result.plan.footsteps.size());
  std::printf("max ZMP tracking error    %.4f m (cart-table vs reference)\n", rep.zmp_err);
  std::printf("min ZMP support margin    %.4f m (multibody, at t = %.3f s)\n", rep.min_margin,
              rep.min_margin_t);
  std::printf("joint limit violations    %d%s%s\n", mo.joint_limit_violations,
              mo.joint_limit_violations ? ", first: " : "", mo.first_limit_violation.c_str());
  std::printf("max joint velocity ratio  %.3f (of the URDF limit)\n", rep.vel_ratio);
  std::printf("final pose error          %.4f m, %.4f rad\n", rep.pose_err, rep.yaw_err);
  if (!checked)
    std::printf("collision                 not checked (no --scenario)\n");
  else if (rep.hit)
    std::printf("collision                 at t = %.3f s, link %s\n", rep.hit->time_s,
                rep.hit->link.c_str());
  else
    std::printf("collision                 none\n");
}

int run(hm::tools::Args& args) {
  const Options opt = parseArgs(args);
  const auto robot = hm::model::RobotModel::loadDefault();
  const hw::WalkingConfig config =
      hw::WalkingConfig::load(opt.config.empty() ? hw::WalkingConfig::defaultPath() : opt.config);
  Input in = opt.plan_json.empty() ? readCommandsFile(opt.commands) : readPlanJson(opt.plan_json);
  std::optional<hm::world::Scenario> scenario;
  if (!opt.scenario.empty()) scenario = hm::world::loadScenario(opt.scenario);
  if (!in.has_start && scenario)
    in.start = {scenario->start.x, scenario->start.y, scenario->start.theta};
  const double waist = in.start_waist ? *in.start_waist : robot->halfSittingWaistHeight();

  const std::string source = opt.plan_json.empty() ? opt.commands : opt.plan_json;
  const Generation g = generate(in, waist, robot, config, opt.repeat, source);
  const Report rep = evaluate(in, g.result, robot, scenario);
  if (!opt.csv.empty()) writeCsv(opt.csv, g.result.motion);
  if (!opt.png.empty()) writePng(opt.png, g.result, rep.multibody_zmp, *robot, scenario, rep.hit);
  if (opt.json)
    printJson(g, rep);
  else
    printText(g, rep, opt.repeat, scenario.has_value());
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return hm::tools::runTool("walk", kUsage, argc, argv, run); }
