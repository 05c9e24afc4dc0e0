// bench_maps: planning time, map build time and grid memory of one scenario (one table row; run
// it once per scene so that the peak RSS is the scene's own), or the ingestion of a synthetic
// 60 × 40 m octomap_server floor map at 0.05 m. scripts/bench_maps.sh prints the whole table.
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include <octomap/OcTree.h>

#include "humanoid_mldof/collision/whole_body_checker.h"
#include "humanoid_mldof/planning/plan.h"
#include "humanoid_mldof/planning/planner_config.h"
#include "humanoid_mldof/world/octomap_io.h"
#include "humanoid_mldof/world/scenario.h"

namespace hc = humanoid_mldof::collision;
namespace hp = humanoid_mldof::planning;
namespace hw = humanoid_mldof::world;

namespace {

void usage(std::ostream& os) {
  os << "usage: bench_maps --scenario FILE [--seeds N] [--time-limit S] [--header]\n"
        "       bench_maps --ingest [--header]\n"
        "  One markdown table row: scene build (boxes -> octree) and snapshot build (CPU time),\n"
        "  grid memory, median planning time over seeds 1..N (multilevel-connect, PlanResult::\n"
        "  time_s), peak RSS of the process.\n"
        "  --ingest: a 60 x 40 m floor at 0.05 m (floor layer, free space above it, walls,\n"
        "  pillars) encoded as octomap_binary, then decoded and snapshotted.\n";
}

// CPU time of this process [s]: the builds are single-threaded, and CPU time does not count
// the time other processes on a shared machine take.
double cpuNow() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}
double seconds(double t0) { return cpuNow() - t0; }

double peakRssMb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024.0;
}

int ingest(bool header) {
  const double res = 0.05;
  auto tree = std::make_shared<octomap::OcTree>(res);
  std::mt19937 rng(1);
  for (double x = -30 + res / 2; x < 30; x += res)
    for (double y = -20 + res / 2; y < 20; y += res) {
      const bool low = rng() % 8 == 0;  // the floor one voxel lower in places
      tree->updateNode(x, y, low ? -res / 2 : res / 2, true, true);
      tree->updateNode(x, y, 1.5 * res, false, true);
      if (std::abs(x) > 29.9 || std::abs(y) > 19.9 || (std::abs(x) < 0.05 && std::abs(y) > 1))
        for (double z = 1.5 * res; z < 2.5; z += res) tree->updateNode(x, y, z, true, true);
    }
  for (int p = 0; p < 200; ++p) {
    const double x0 = -28 + 56.0 * (rng() % 1000) / 1000.0,
                 y0 = -18 + 36.0 * (rng() % 1000) / 1000.0;
    for (double x = x0; x < x0 + 0.4; x += res)
      for (double y = y0; y < y0 + 0.4; y += res)
        for (double z = 1.5 * res; z < 1.2; z += res) tree->updateNode(x, y, z, true, true);
  }
  tree->updateInnerOccupancy();
  const hw::OctomapMessage msg = hw::encodeOctomap(*tree, true);
  tree.reset();
  double t0 = cpuNow();
  std::shared_ptr<const octomap::OcTree> decoded = hw::decodeOctomap(msg);
  const double t_decode = seconds(t0);
  t0 = cpuNow();
  auto map = hc::MapSnapshot::create(decoded);
  const double t_snap = seconds(t0);
  if (header) {
    std::printf(
        "| map | message | leaves | decode | snapshot | total | obstacle voxels | grid | "
        "bytes/voxel |\n|---|---|---|---|---|---|---|---|---|\n");
  }
  std::printf(
      "| 60 x 40 m floor at 0.05 m | %.1f MB | %zu | %.0f ms | %.0f ms | %.0f ms | %zu | "
      "%.1f MB | %.2f |\n",
      msg.data.size() / 1e6, decoded->getNumLeafNodes(), 1e3 * t_decode, 1e3 * t_snap,
      1e3 * (t_decode + t_snap), map->occupiedVoxels(), map->gridBytes() / 1e6,
      double(map->gridBytes()) / std::max<std::size_t>(1, map->occupiedVoxels()));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::string path;
  int seeds = 5;
  double time_limit = 5.0;
  bool header = false, do_ingest = false;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      auto value = [&]() -> std::string {
        if (i + 1 >= argc) throw std::runtime_error(a + " needs a value");
        return argv[++i];
      };
      if (a == "--scenario") {
        path = value();
      } else if (a == "--seeds") {
        seeds = std::stoi(value());
        if (seeds < 1) throw std::runtime_error("--seeds must be >= 1");
      } else if (a == "--time-limit") {
        time_limit = std::stod(value());
        if (!(time_limit > 0)) throw std::runtime_error("--time-limit must be > 0");
      } else if (a == "--header") {
        header = true;
      } else if (a == "--ingest") {
        do_ingest = true;
      } else if (a == "-h" || a == "--help") {
        usage(std::cout);
        return 0;
      } else {
        throw std::runtime_error("unknown argument '" + a + "'");
      }
    }
    if (path.empty() && !do_ingest) throw std::runtime_error("--scenario FILE or --ingest");
  } catch (const std::exception& e) {
    std::cerr << "bench_maps: " << e.what() << "\n";
    usage(std::cerr);
    return 1;
  }
  try {
    if (do_ingest) return ingest(header);
    const hw::Scenario sc = hw::loadScenario(path);
    double t0 = cpuNow();
    std::shared_ptr<const octomap::OcTree> tree = hw::buildOctree(sc);
    const double t_tree = seconds(t0);
    t0 = cpuNow();
    auto map = hc::MapSnapshot::create(tree);
    const double t_snap = seconds(t0);
    hp::PlanRequest req;
    req.scenario = sc;
    req.map = map;
    req.config = hp::loadPlannerConfig(hp::defaultPlannerConfigPath());
    req.time_limit_s = time_limit;
    std::vector<double> times;
    std::vector<double> nodes;
    int solved = 0;
    for (int s = 1; s <= seeds; ++s) {
      req.seed = static_cast<std::uint32_t>(s);
      const hp::PlanResult r = hp::plan(req);
      solved += r.solved;
      times.push_back(r.time_s);
      nodes.push_back(static_cast<double>(r.nodes));
    }
    auto median = [](std::vector<double> v) {
      std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
      return v[v.size() / 2];
    };
    const auto& g = map->gridSize();
    if (header) {
      std::printf(
          "| area | pillars | res | bounding box [voxels] | obstacle voxels | octree build "
          "| snapshot build | grid | bytes/voxel | plan (median) | nodes | solved | "
          "peak RSS |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    }
    const double bx = sc.bounds.x_max - sc.bounds.x_min, by = sc.bounds.y_max - sc.bounds.y_min;
    std::printf(
        "| %g x %g m | %zu | %g m | %.2g | %.3g | %.2f s | %.0f ms | %.1f MB | %.2f | "
        "%.2f ms | %.0f | %d/%d | %.0f MB |%s\n",
        bx, by, sc.obstacles.size(), sc.resolution, double(g[0]) * g[1] * g[2],
        double(map->occupiedVoxels()), t_tree, 1e3 * t_snap, map->gridBytes() / 1e6,
        double(map->gridBytes()) / std::max<std::size_t>(1, map->occupiedVoxels()),
        1e3 * median(times), median(nodes), solved, seeds, peakRssMb(),
        map->usesFallback() ? " FCL fallback" : "");
  } catch (const std::exception& e) {
    std::cerr << "bench_maps: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
