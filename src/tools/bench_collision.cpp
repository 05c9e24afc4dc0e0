// bench_collision: median µs per whole-body check and per head preview of the fast checker, and
// of the naïve FCL baseline (every shape straight against the fcl::OcTree; FCL distance for the
// preview), on the same random states, at 0.02 m and 0.05 m.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <octomap/OcTree.h>

#include "cli_args.h"
#include "humanoid_mldof/collision/whole_body_checker.h"
#include "humanoid_mldof/common/statistics.h"
#include "humanoid_mldof/model/robot_model.h"
#include "humanoid_mldof/world/scenario.h"

namespace hc = humanoid_mldof::collision;
namespace hm = humanoid_mldof::model;
namespace hw = humanoid_mldof::world;
namespace hcm = humanoid_mldof::common;

namespace {

const char* kUsage =
    "usage: bench_collision --scenario FILE [--json] [--states N] [--seed S]\n"
    "  Random states in the scenario bounds (theta uniform, waist uniform in 0.33-0.67 m, Table "
    "I)\n"
    "  at 0.02 m and 0.05 m: median us per whole-body check, per head preview, per naive\n"
    "  FCL check (every shape vs fcl::OcTree) and naive preview (FCL distance).\n";

struct Options {
  std::string scenario_path;
  bool json = false;
  long states = 2000;
  unsigned long seed = 1;
};

Options parseArgs(humanoid_mldof::tools::Args& args) {
  Options o;
  while (args.next()) {
    if (args.is("--scenario"))
      o.scenario_path = args.value("FILE");
    else if (args.is("--json"))
      o.json = true;
    else if (args.is("--states"))
      o.states = static_cast<long>(args.integer(1, std::numeric_limits<long>::max()));
    else if (args.is("--seed"))
      o.seed =
          static_cast<unsigned long>(args.integer(0, std::numeric_limits<long long>::max(), "S"));
    else
      args.unknown();
  }
  if (o.scenario_path.empty())
    throw humanoid_mldof::tools::UsageError("--scenario FILE is required");
  return o;
}

template <typename F>
double timeUs(F&& f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  const auto t1 = std::chrono::steady_clock::now();
  return std::chrono::duration<double, std::micro>(t1 - t0).count();
}

int run(humanoid_mldof::tools::Args& args) {
  const Options o = parseArgs(args);
  const std::string& scenario_path = o.scenario_path;
  const bool json = o.json;
  const long states = o.states;
  const unsigned long seed = o.seed;
  const hw::Scenario scenario = hw::loadScenario(scenario_path);
  const hm::RobotModelConstPtr robot = hm::RobotModel::loadDefault();
  const double z_lo = std::max(0.33, robot->minWaistHeight());
  const double z_hi = std::min(0.67, robot->maxWaistHeight());
  if (!json) {
    std::printf("scenario %s (%s), %ld states, seed %lu, waist %.3f-%.3f m\n",
                scenario.name.c_str(), scenario_path.c_str(), states, seed, z_lo, z_hi);
    std::printf("%8s %10s %12s %12s %8s %12s %14s %8s %9s\n", "res[m]", "voxels", "check[us]",
                "naive[us]", "speedup", "preview[us]", "naive_prev[us]", "speedup", "disagree");
  }
  for (double res : {0.02, 0.05}) {
    std::shared_ptr<const octomap::OcTree> tree = hw::buildOctree(scenario, res);
    auto map = hc::MapSnapshot::create(tree);
    hc::WholeBodyChecker checker(robot, map);
    hc::NaiveChecker naive(map);
    const double D = checker.options().preview_distance;

    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> ux(scenario.bounds.x_min, scenario.bounds.x_max);
    std::uniform_real_distribution<double> uy(scenario.bounds.y_min, scenario.bounds.y_max);
    std::uniform_real_distribution<double> ut(-M_PI, M_PI);
    std::uniform_real_distribution<double> uz(z_lo, z_hi);
    std::vector<hm::BodyState> sample(states);
    for (auto& s : sample) {
      s.x = ux(rng);
      s.y = uy(rng);
      s.theta = ut(rng);
      s.waist_height = uz(rng);
    }
    std::vector<double> t_check, t_naive, t_prev, t_naive_prev, near_check, near_naive;
    long disagree_check = 0, disagree_prev = 0, colliding = 0, firing = 0;
    const auto head_bit = 1u << static_cast<int>(hc::BodyPart::Head);
    for (long i = 0; i < states; ++i) {
      const hm::BodyState& s = sample[i];
      bool free = false, fires = false, naive_hit = false, naive_fires = false;
      t_check.push_back(timeUs([&] { free = checker.isFree(s); }));
      t_prev.push_back(timeUs([&] { fires = checker.previewFires(s, hc::BodyPart::Head); }));
      const hc::PlacedShapes shapes = checker.worldShapes(s);
      hc::PlacedShapes head;
      for (const auto& p : shapes)
        if (p.parts & head_bit) head.push_back(p);
      t_naive.push_back(timeUs([&] { naive_hit = naive.collides(shapes); }));
      t_naive_prev.push_back(timeUs([&] { naive_fires = naive.distance(head) <= D; }));
      // "Near": some occupied voxel inside the body's world AABB (the first cull fails).
      Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = -lo, a, b;
      for (const auto& p : shapes) {
        hc::shapeAabb(p, &a, &b);
        lo = lo.cwiseMin(a);
        hi = hi.cwiseMax(b);
      }
      if (map->countOccupied(map->voxelRange(lo, hi)) > 0) {
        near_check.push_back(t_check.back());
        near_naive.push_back(t_naive.back());
      }
      colliding += !free;
      firing += fires;
      disagree_check += free == naive_hit;
      disagree_prev += fires != naive_fires;
      if ((i + 1) % 1000 == 0 && i + 1 < states)
        std::fprintf(stderr, "bench_collision: res %.2f: %ld/%ld states\n", res, i + 1, states);
    }
    const double mc = hcm::median(t_check), mn = hcm::median(t_naive), mp = hcm::median(t_prev),
                 mnp = hcm::median(t_naive_prev);
    if (json) {
      // One JSON object per line, keys in this order (scripts compare runs line by line).
      std::printf(
          "{\"resolution\": %.2f, \"whole_body_check_us\": %.3f, \"naive_check_us\": %.3f, "
          "\"preview_us\": %.3f, \"naive_preview_us\": %.3f, \"states\": %ld}\n",
          res, mc, mn, mp, mnp, states);
      std::fflush(stdout);
    } else {
      std::printf("%8.2f %10zu %12.2f %12.2f %7.1fx %12.2f %14.2f %7.1fx %4ld/%-4ld\n", res,
                  map->occupiedVoxels(), mc, mn, mn / mc, mp, mnp, mnp / mp, disagree_check,
                  disagree_prev);
      std::printf("%8s colliding states %ld (%.1f%%), head preview fires %ld (%.1f%%)\n", "",
                  colliding, 100.0 * colliding / states, firing, 100.0 * firing / states);
      std::printf("%8s near-obstacle states %zu: check %.2f us, naive %.2f us (%.1fx)\n", "",
                  near_check.size(), hcm::median(near_check), hcm::median(near_naive),
                  hcm::median(near_naive) / std::max(1e-9, hcm::median(near_check)));
    }
  }
  if (!json)
    std::printf("disagree = fast vs naive FCL verdicts (check/preview); boundary cases only\n");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return humanoid_mldof::tools::runTool("bench_collision", kUsage, argc, argv, run);
}
