#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <octomap/OcTreeKey.h>

#include "humanoid_mldof/world/world_error.h"

namespace octomap {
class OcTree;
}

namespace humanoid_mldof {
namespace world {

// Reads an OctoMap file: `.bt` (binary occupancy) or `.ot` (full, AbstractOcTree format, class
// "OcTree" only). Throws WorldError on a missing/unreadable file, a non-octree, a wrong class,
// bad resolution, an empty map or truncated/corrupted data.
std::shared_ptr<octomap::OcTree> readOctreeFile(const std::string& path);
// Writes `.bt` (or `.ot` when the path ends in ".ot"). Throws WorldError on failure.
void writeOctreeFile(const octomap::OcTree& tree, const std::string& path);

// The fields of octomap_msgs/Octomap minus the header (this package's msg/Octomap.msg has the
// same fields, hence the same wire format). Kept ROS-free so the core can decode either type.
struct OctomapMessage {
  bool binary = true;  // true: writeBinaryData stream; false: writeData (full) stream
  std::string id = "OcTree";
  double resolution = 0.0;
  std::vector<int8_t> data;
};

// Same stream formats as octomap_msgs' binaryMapToMsg / fullMapToMsg.
OctomapMessage encodeOctomap(const octomap::OcTree& tree, bool binary);
// Same as octomap_msgs' binaryMsgToMap / fullMsgToMap, validated. Throws WorldError.
std::shared_ptr<octomap::OcTree> decodeOctomap(const OctomapMessage& msg);

// Occupied voxels at the finest resolution (pruned leaves expanded): count, and the sorted keys
// (ordered by k[0], k[1], k[2]).
std::uint64_t countOccupiedVoxels(const octomap::OcTree& tree);
std::vector<octomap::OcTreeKey> occupiedVoxelKeys(const octomap::OcTree& tree);

}  // namespace world
}  // namespace humanoid_mldof
