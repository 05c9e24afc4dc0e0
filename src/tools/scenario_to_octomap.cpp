// scenario_to_octomap SCENARIO.yaml OUT.bt [--resolution R]
// Writes a scenario's map (its `map` file plus its boxes) as an OctoMap file that OctoMap's own
// tools open (octovis, bt2vrml, convert_octree). OUT.ot writes the full format instead.
#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include <octomap/OcTree.h>

#include "cli_args.h"
#include "humanoid_mldof/world/octomap_io.h"
#include "humanoid_mldof/world/scenario.h"

namespace {

const char* kUsage =
    "usage: scenario_to_octomap SCENARIO.yaml OUT.bt [--resolution R]\n"
    "  Writes the scenario's map (its optional `map` file plus its obstacle boxes, filled\n"
    "  solid) to OUT.bt (binary occupancy; OUT.ot: full probabilities).\n"
    "  --resolution R  voxel size in metres (default: the scenario's `resolution`)\n";

int run(humanoid_mldof::tools::Args& args) {
  std::vector<std::string> positional;
  double resolution = 0.0;
  while (args.next()) {
    if (args.is("--resolution")) {
      resolution = args.number("R");
      if (!std::isfinite(resolution) || resolution <= 0.0) args.fail("expected a number > 0");
    } else if (args.positional()) {
      positional.push_back(args.arg());
    } else {
      args.unknown();
    }
  }
  if (positional.size() != 2)
    throw humanoid_mldof::tools::UsageError("expected SCENARIO.yaml and OUT.bt");

  const auto scenario = humanoid_mldof::world::loadScenario(positional[0]);
  const auto tree = humanoid_mldof::world::buildOctree(scenario, resolution);
  humanoid_mldof::world::writeOctreeFile(*tree, positional[1]);
  std::cout << "scenario '" << scenario.name << "': " << scenario.obstacles.size() << " boxes"
            << (scenario.map_path.empty() ? "" : " + map " + scenario.map_path) << " at "
            << tree->getResolution() << " m: " << humanoid_mldof::world::countOccupiedVoxels(*tree)
            << " occupied voxels, " << tree->getNumLeafNodes() << " leaves -> " << positional[1]
            << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return humanoid_mldof::tools::runTool("scenario_to_octomap", kUsage, argc, argv, run);
}
