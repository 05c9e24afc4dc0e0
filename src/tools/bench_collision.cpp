// bench_collision: median µs per whole-body check and per head preview of the fast checker, and
// of the naïve FCL baseline (every shape straight against the fcl::OcTree; FCL distance for the
// preview), on the same random states, at 0.02 m and 0.05 m.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include <octomap/OcTree.h>

#include "humanoid_mldof/collision/whole_body_checker.h"
#include "humanoid_mldof/model/robot_model.h"
#include "humanoid_mldof/world/scenario.h"

namespace hc = humanoid_mldof::collision;
namespace hm = humanoid_mldof::model;
namespace hw = humanoid_mldof::world;

namespace {

void usage(std::ostream& os) {
  os << "usage: bench_collision --scenario FILE [--json] [--states N] [--seed S]\n"
        "  Random states in the scenario bounds (theta uniform, waist uniform in 0.33-0.67 m, Table I)\n"
        "  at 0.02 m and 0.05 m: median us per whole-body check, per head preview, per naive\n"
        "  FCL check (every shape vs fcl::OcTree) and naive preview (FCL distance).\n";
}

template <typename T>
bool parseInteger(const std::string& text, T* out) {
  try {
    std::size_t used = 0;
    const long long v = std::stoll(text, &used);
    if (used != text.size()) return false;
    *out = static_cast<T>(v);
    return true;
  } catch (const std::exception&) {
    return false;
  }
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

template <typename F>
double timeUs(F&& f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  const auto t1 = std::chrono::steady_clock::now();
  return std::chrono::duration<double, std::micro>(t1 - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  std::string scenario_path;
  bool json = false;
  long states = 2000;
  unsigned long seed = 1;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      auto value = [&]() -> std::string {
        if (i + 1 >= argc) throw std::runtime_error(a + " needs a value");
        return argv[++i];
      };
      if (a == "--scenario") {
        scenario_path = value();
      } else if (a == "--json") {
        json = true;
      } else if (a == "--states") {
        const std::string v = value();
        if (!parseInteger(v, &states) || states < 1)
          throw std::runtime_error("--states: '" + v + "' is not a positive integer");
      } else if (a == "--seed") {
        const std::string v = value();
        long long s = 0;
        if (!parseInteger(v, &s) || s < 0)
          throw std::runtime_error("--seed: '" + v + "' is not a non-negative integer");
        seed = static_cast<unsigned long>(s);
      } else if (a == "-h" || a == "--help") {
        usage(std::cout);
        return 0;
      } else {
        throw std::runtime_error("unknown argument '" + a + "'");
      }
    }
    if (scenario_path.empty()) throw std::runtime_error("--scenario FILE is required");
  } catch (const std::exception& e) {
    std::cerr << "bench_collision: " << e.what() << "\n";
    usage(std::cerr);
    return 1;
  }

  try {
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
      const double mc = median(t_check), mn = median(t_naive), mp = median(t_prev),
                   mnp = median(t_naive_prev);
      if (json) {
        // The exact line format (keys in this order, ", " and ": " separators).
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
                    near_check.size(), median(near_check), median(near_naive),
                    median(near_naive) / std::max(1e-9, median(near_check)));
      }
    }
    if (!json)
      std::printf("disagree = fast vs naive FCL verdicts (check/preview); boundary cases only\n");
  } catch (const std::exception& e) {
    std::cerr << "bench_collision: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
