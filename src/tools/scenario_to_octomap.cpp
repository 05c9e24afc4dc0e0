// scenario_to_octomap SCENARIO.yaml OUT.bt [--resolution R]
// Writes a scenario's map (its `map` file plus its boxes) as an OctoMap file that OctoMap's own
// tools open (octovis, bt2vrml, convert_octree). OUT.ot writes the full format instead.
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include <octomap/OcTree.h>

#include "humanoid_mldof/world/octomap_io.h"
#include "humanoid_mldof/world/scenario.h"

namespace {

void usage(std::ostream& os) {
  os << "usage: scenario_to_octomap SCENARIO.yaml OUT.bt [--resolution R]\n"
        "  Writes the scenario's map (its optional `map` file plus its obstacle boxes, filled\n"
        "  solid) to OUT.bt (binary occupancy; OUT.ot: full probabilities).\n"
        "  --resolution R  voxel size in metres (default: the scenario's `resolution`)\n";
}

int fail(const std::string& msg) {
  std::cerr << "scenario_to_octomap: " << msg << "\n";
  usage(std::cerr);
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> positional;
  double resolution = 0.0;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "-h" || arg == "--help") {
      usage(std::cout);
      return 0;
    } else if (arg == "--resolution") {
      if (i + 1 >= argc) return fail("--resolution needs a value");
      const std::string value = argv[++i];
      char* end = nullptr;
      resolution = std::strtod(value.c_str(), &end);
      if (value.empty() || *end != '\0' || !std::isfinite(resolution) || resolution <= 0.0) {
        return fail("--resolution: expected a number > 0, got '" + value + "'");
      }
    } else if (arg.rfind("--", 0) == 0) {
      return fail("unknown option '" + arg + "'");
    } else {
      positional.push_back(arg);
    }
  }
  if (positional.size() != 2) return fail("expected SCENARIO.yaml and OUT.bt");

  try {
    const auto scenario = humanoid_mldof::world::loadScenario(positional[0]);
    const auto tree = humanoid_mldof::world::buildOctree(scenario, resolution);
    humanoid_mldof::world::writeOctreeFile(*tree, positional[1]);
    std::cout << "scenario '" << scenario.name << "': " << scenario.obstacles.size() << " boxes"
              << (scenario.map_path.empty() ? "" : " + map " + scenario.map_path) << " at "
              << tree->getResolution()
              << " m: " << humanoid_mldof::world::countOccupiedVoxels(*tree) << " occupied voxels, "
              << tree->getNumLeafNodes() << " leaves -> " << positional[1] << "\n";
  } catch (const humanoid_mldof::world::WorldError& e) {
    std::cerr << "scenario_to_octomap: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
