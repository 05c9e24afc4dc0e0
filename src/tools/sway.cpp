// sway: measures how far the executed walk strays from the planned path, per kind of motion and
// per waist height (walking/sway.h), with the walking pattern generator.
//
//   sway [--config walking.yaml] [--yaml | --transitions | --toe-in]
//
// Prints one row per (kind, waist height): the largest lateral and fore-aft deviation of
// base_link from the commands' arcs in the robot frame [m], and the yaw deviation [deg], over a
// fixed set of walks of that kind (short planner inputs and long moves). --yaml prints the
// per-kind maxima over every waist height in config/sway.yaml's form instead (without the safety
// margin, which that file adds; `any` also covers the maxima of every kind). The table's last
// column is the least multibody-ZMP margin in the support polygon over those walks [m].
// --transitions measures the walks in which moves of one kind flow into moves of another (the
// short walk's legs) against config/sway.yaml: each part of the path is checked with a kind (Any
// over the first sub-moves after a change of kind, the move's own kind beyond:
// collision/motion_kind.h); per waist height it prints, per kind, the largest deviation of the
// frames that kind's margins cover (walking/sway.h, KindSway), and the frames no checked point
// covers (exit status 2 when there are any). --toe-in measures the inner foot's toe-in on turns:
// for max_turn_inward from 0 to max_turn (2.5 deg apart, the rest of the config as given) it
// walks the turn and mixed walks at every waist height and prints their footsteps, how many toe
// in and by how much at most (the sequencer takes a toe-in only where its own checks accept it:
// sole_clearance, reach, the leg joints' margins), the least gap between the two soles in double
// support, and the least multibody-ZMP margin over the turns in place and over all those walks
// (at the waist height given last). Plain C++ (no ROS master needed).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "humanoid_mldof/model/robot_model.h"
#include "humanoid_mldof/walking/multibody_zmp.h"
#include "humanoid_mldof/walking/pattern_generator.h"
#include "humanoid_mldof/walking/sway.h"
#include "humanoid_mldof/walking/walking_config.h"

namespace hm = humanoid_mldof;
namespace hw = humanoid_mldof::walking;

namespace {
constexpr double kDeg = M_PI / 180.0;

// Corners of a sole rectangle on the ground.
std::vector<Eigen::Vector2d> corners(const hw::SolePose& p, double length, double width) {
  std::vector<Eigen::Vector2d> c;
  for (double sx : {-0.5, 0.5})
    for (double sy : {-0.5, 0.5}) c.push_back(p.compose({sx * length, sy * width, 0}).position());
  std::swap(c[2], c[3]);  // counter-clockwise order
  return c;
}

// Distance between two disjoint convex polygons: the least corner-to-edge distance.
double polygonGap(const std::vector<Eigen::Vector2d>& a, const std::vector<Eigen::Vector2d>& b) {
  double d = std::numeric_limits<double>::infinity();
  for (int pass = 0; pass < 2; ++pass) {
    const auto& p = pass == 0 ? a : b;
    const auto& q = pass == 0 ? b : a;
    for (const Eigen::Vector2d& c : p)
      for (std::size_t k = 0; k < q.size(); ++k) {
        const Eigen::Vector2d e0 = q[k], e = q[(k + 1) % q.size()] - e0;
        const double t = std::clamp((c - e0).dot(e) / e.squaredNorm(), 0.0, 1.0);
        d = std::min(d, (c - e0 - t * e).norm());
      }
  }
  return d;
}

// The toe-in sweep (--toe-in).
int toeIn(const hm::model::RobotModelConstPtr& robot, const hw::WalkingConfig& cfg,
          const std::vector<double>& heights) {
  std::vector<hw::WalkCommands> walks;
  std::size_t turns = 0;  // walks[0, turns) turn in place, the rest are mixed
  for (const auto& kw : hw::swayMeasurementWalks())
    if (kw.first == hm::collision::MotionKind::Turn) {
      walks.insert(walks.begin(), kw.second.begin(), kw.second.end());
      turns = kw.second.size();
    } else if (kw.first == hm::collision::MotionKind::Any) {
      walks.insert(walks.end(), kw.second.begin(), kw.second.end());
    }
  const hm::model::LegGeometry& g = robot->legGeometry(hm::model::Side::Left);
  std::printf("%10s %6s %7s %11s %12s %11s %11s %10s\n", "inward_deg", "steps", "toe_in",
              "max_toe_in", "min_sole_gap", "turn_zmp", "zmp_margin", "at_waist");
  for (double inward = 0.0; inward <= cfg.max_turn / kDeg + 1e-9; inward += 2.5) {
    hw::WalkingConfig c = cfg;
    c.max_turn_inward = inward * kDeg;
    hw::PatternGenerator gen(robot, c);
    int steps = 0, toe_in = 0;
    double max_toe_in = 0.0, gap = std::numeric_limits<double>::infinity();
    double margin = std::numeric_limits<double>::infinity(), at = 0.0, turn_margin = margin;
    for (double z : heights) {
      for (std::size_t w = 0; w < walks.size(); ++w) {
        hw::WalkCommands cmds = walks[w];
        const hw::WalkResult r = hw::walkWithinWaistRange(gen, &cmds, {0, 0, 0}, z);
        const hw::FootstepPlan& p = r.plan;
        steps += static_cast<int>(p.footsteps.size());
        for (const hw::Footstep& f : p.footsteps) {
          const hw::Phase& ph = p.phases[p.phaseIndexAtTick(std::lround(f.t_liftoff / c.dt))];
          const hw::SolePose& sup =
              f.swing == hm::model::Side::Left ? ph.right_begin : ph.left_begin;
          const double yaw = hw::landingRelativeToSupport(sup, f.to, f.swing).yaw;
          if (yaw < -1e-6) ++toe_in;
          max_toe_in = std::max(max_toe_in, -yaw);
          gap = std::min(gap, polygonGap(corners(sup, g.sole_length, g.sole_width),
                                         corners(f.to, g.sole_length, g.sole_width)));
        }
        const double m = hw::minZmpSupportMargin(gen.model(), r.motion);
        if (w < turns) turn_margin = std::min(turn_margin, m);
        if (m < margin) {
          margin = m;
          at = z;
        }
      }
    }
    std::printf("%10.1f %6d %7d %11.2f %12.4f %11.4f %11.4f %10.3f\n", inward, steps, toe_in,
                max_toe_in / kDeg, gap, turn_margin, margin, at);
    std::fflush(stdout);
  }
  return 0;
}
}  // namespace

int main(int argc, char** argv) {
  std::string config_path;
  bool yaml = false, transitions = false, toe_in = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--config" && i + 1 < argc) {
      config_path = argv[++i];
    } else if (a == "--yaml") {
      yaml = true;
    } else if (a == "--transitions") {
      transitions = true;
    } else if (a == "--toe-in") {
      toe_in = true;
    } else {
      std::cerr << "usage: sway [--config walking.yaml] [--yaml | --transitions | --toe-in]\n";
      return 1;
    }
  }
  try {
    auto robot = hm::model::RobotModel::loadDefault();
    const hw::WalkingConfig cfg =
        config_path.empty() ? hw::WalkingConfig::defaults() : hw::WalkingConfig::load(config_path);
    hw::PatternGenerator gen(robot, cfg);
    const std::vector<double> heights = hw::swayMeasurementHeights(robot->halfSittingWaistHeight());
    if (toe_in) return toeIn(robot, cfg, heights);
    std::map<std::string, hw::SwayDeviation> per_kind;
    double min_margin = std::numeric_limits<double>::infinity();
    if (transitions) {
      const hm::collision::SwayMargins margins = hm::collision::loadSwayMargins();
      std::printf("%-9s %7s %9s %9s %8s %9s\n", "kind", "waist", "lateral", "fore_aft", "yaw_deg",
                  "uncovered");
      const auto walks = hw::swayTransitionWalks();
      int uncovered = 0;
      for (double z : heights) {
        const hw::KindSway k = hw::measureTransitions(gen, walks, z, margins);
        uncovered += k.uncovered;
        for (hm::collision::MotionKind kind : hm::collision::kAllMotionKinds) {
          const hw::SwayDeviation& d = k[kind];
          std::printf("%-9s %7.3f %9.4f %9.4f %8.3f\n", hm::collision::toString(kind).c_str(), z,
                      d.lateral, d.fore_aft, d.yaw / kDeg);
        }
        std::printf("%-9s %7.3f %9.4f %9.4f %8.3f %9d\n", "uncovered", z,
                    k.worst_uncovered.lateral, k.worst_uncovered.fore_aft,
                    k.worst_uncovered.yaw / kDeg, k.uncovered);
      }
      std::printf("frames outside the margins of every checked point: %d\n", uncovered);
      return uncovered == 0 ? 0 : 2;
    }
    if (!yaml)
      std::printf("%-9s %7s %9s %9s %8s %10s\n", "kind", "waist", "lateral", "fore_aft", "yaw_deg",
                  "zmp_margin");
    for (const auto& kw : hw::swayMeasurementWalks()) {
      const std::string name = hm::collision::toString(kw.first);
      for (double z : heights) {
        double margin = 0.0;
        const hw::SwayDeviation worst =
            hw::measureKind(gen, kw.second, z, yaml ? nullptr : &margin);
        per_kind[name].max(worst);
        min_margin = std::min(min_margin, margin);
        if (!yaml)
          std::printf("%-9s %7.3f %9.4f %9.4f %8.3f %10.4f\n", name.c_str(), z, worst.lateral,
                      worst.fore_aft, worst.yaw / kDeg, margin);
      }
    }
    for (const auto& k : per_kind) per_kind["any"].max(k.second);
    if (!yaml)
      std::printf("least multibody ZMP margin in the support polygon: %.4f m\n", min_margin);
    if (yaml) {
      for (const auto& k : per_kind)
        std::printf("%s: {lateral: %.4f, fore_aft: %.4f, yaw_deg: %.3f}\n", k.first.c_str(),
                    k.second.lateral, k.second.fore_aft, k.second.yaw / kDeg);
    }
  } catch (const std::exception& e) {
    std::cerr << "sway: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
