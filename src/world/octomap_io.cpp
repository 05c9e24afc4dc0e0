#include "humanoid_mldof/world/octomap_io.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include <octomap/AbstractOcTree.h>
#include <octomap/OcTree.h>

namespace humanoid_mldof {
namespace world {
namespace {

// OcTree's fixed depth: keys are 16 bit per axis.
constexpr int kTreeDepth = 16;
constexpr char kBinaryHeader[] = "# Octomap OcTree binary file";
constexpr char kFullHeader[] = "# Octomap OcTree file";

// OctoMap's readers trust their input: they recurse without a depth limit and read past a
// truncated stream with uninitialised bytes. So every stream is walked here first, bounded by
// the data size and the tree depth, and only a structurally valid one is handed to OctoMap.
class StreamWalker {
 public:
  StreamWalker(const char* data, std::size_t size, std::string context)
      : data_(reinterpret_cast<const unsigned char*>(data)),
        size_(size),
        ctx_(std::move(context)) {}

  // writeBinaryData layout: per inner node 2 bytes holding 2 bits per child (bit 2i alone: free
  // leaf, bit 2i+1 alone: occupied leaf, both: inner node, none: unknown), then the inner
  // children depth first.
  std::size_t walkBinary() {
    nodes_ = 1;
    binaryNode(0, true);
    checkConsumed();
    return nodes_;
  }

  // writeData layout: per node its float log-odds, 1 byte child mask, then the children.
  std::size_t walkFull() {
    nodes_ = 0;
    fullNode(0);
    checkConsumed();
    return nodes_;
  }

 private:
  void fail(const std::string& why) const {
    throw WorldError(ctx_ + ": corrupted octree data: " + why + " (at byte " +
                     std::to_string(pos_) + " of " + std::to_string(size_) + ")");
  }
  void need(std::size_t n) const {
    if (pos_ + n > size_) {
      throw WorldError(ctx_ + ": truncated octree data: needs more than " + std::to_string(size_) +
                       " bytes");
    }
  }
  void checkConsumed() const {
    if (pos_ != size_) {
      throw WorldError(ctx_ + ": corrupted octree data: " + std::to_string(size_ - pos_) +
                       " trailing bytes after the tree (tree ends at byte " + std::to_string(pos_) +
                       " of " + std::to_string(size_) + ")");
    }
  }

  void binaryNode(int depth, bool is_root) {
    need(2);
    const unsigned bits = data_[pos_] | (static_cast<unsigned>(data_[pos_ + 1]) << 8);
    pos_ += 2;
    int children = 0;
    bool inner[8];
    for (int i = 0; i < 8; ++i) {
      const unsigned code = (bits >> (2 * i)) & 3u;
      inner[i] = code == 3u;
      if (code != 0u) ++children;
    }
    // OctoMap's writer marks a node "has children" only when it has some.
    if (!is_root && children == 0)
      fail("inner node without children at depth " + std::to_string(depth));
    nodes_ += children;
    for (int i = 0; i < 8; ++i) {
      if (!inner[i]) continue;
      if (depth + 1 >= kTreeDepth)
        fail("tree deeper than " + std::to_string(kTreeDepth) + " levels");
      binaryNode(depth + 1, false);
    }
  }

  void fullNode(int depth) {
    need(sizeof(float) + 1);
    float value;
    std::memcpy(&value, data_ + pos_, sizeof(float));
    pos_ += sizeof(float);
    const unsigned mask = data_[pos_++];
    ++nodes_;
    if (!std::isfinite(value)) fail("non-finite log-odds value");
    if (mask != 0 && depth >= kTreeDepth) {
      fail("tree deeper than " + std::to_string(kTreeDepth) + " levels");
    }
    for (int i = 0; i < 8; ++i) {
      if (mask & (1u << i)) fullNode(depth + 1);
    }
  }

  const unsigned char* data_;
  std::size_t size_;
  std::string ctx_;
  std::size_t pos_ = 0;
  std::size_t nodes_ = 0;
};

void checkResolution(double res, const std::string& ctx) {
  if (!std::isfinite(res) || res <= 0.0) {
    std::ostringstream os;
    os << ctx << ": invalid resolution " << res << " (must be a finite number > 0)";
    throw WorldError(os.str());
  }
}

void checkId(const std::string& id, const std::string& ctx) {
  if (id != "OcTree") {
    throw WorldError(ctx + ": unsupported octree id '" + id + "' (only 'OcTree' is accepted)");
  }
}

struct FileHeader {
  bool binary = true;
  std::string id;
  std::size_t size = 0;
  double res = 0.0;
  std::size_t data_offset = 0;
};

// Same header grammar as AbstractOcTree::readHeader / readBinaryFileHeader: a first line that
// names the format, then "id", "size", "res" tokens and comments up to the line "data".
FileHeader parseHeader(const std::string& bytes, const std::string& path) {
  FileHeader h;
  const std::size_t eol = bytes.find('\n');
  const std::string first = bytes.substr(0, eol);
  if (first.compare(0, std::strlen(kBinaryHeader), kBinaryHeader) == 0) {
    h.binary = true;
  } else if (first.compare(0, std::strlen(kFullHeader), kFullHeader) == 0) {
    h.binary = false;
  } else {
    throw WorldError(path + ": not an OctoMap file (the first line is not '" + kBinaryHeader +
                     "' or '" + kFullHeader + "')");
  }
  if (eol == std::string::npos) throw WorldError(path + ": truncated OctoMap header");
  std::size_t pos = eol + 1;
  bool have_id = false, have_size = false, have_res = false;
  while (true) {
    const std::size_t end = bytes.find('\n', pos);
    if (end == std::string::npos) {
      throw WorldError(path + ": truncated OctoMap header (no 'data' line)");
    }
    std::istringstream line(bytes.substr(pos, end - pos));
    pos = end + 1;
    std::string token;
    if (!(line >> token) || token[0] == '#') continue;
    if (token == "data") break;
    if (token == "id") {
      have_id = static_cast<bool>(line >> h.id);
    } else if (token == "size") {
      long long size = -1;
      have_size = static_cast<bool>(line >> size) && size >= 0;
      h.size = static_cast<std::size_t>(std::max(0LL, size));
    } else if (token == "res") {
      std::string text;
      line >> text;
      try {
        std::size_t used = 0;
        h.res = std::stod(text, &used);
        have_res = used == text.size();
      } catch (const std::exception&) {
        have_res = false;
      }
    }
    // Unknown keywords are skipped, as OctoMap does.
  }
  if (!have_id) throw WorldError(path + ": OctoMap header lacks a valid 'id' line");
  if (!have_size) throw WorldError(path + ": OctoMap header lacks a valid 'size' line");
  if (!have_res) throw WorldError(path + ": OctoMap header lacks a valid 'res' line");
  h.data_offset = pos;
  return h;
}

bool hasExtension(const std::string& path, const std::string& ext) {
  std::string e = std::filesystem::path(path).extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e == ext;
}

}  // namespace

std::shared_ptr<octomap::OcTree> readOctreeFile(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw WorldError(path + ": file not found");
  if (!std::filesystem::is_regular_file(path, ec)) throw WorldError(path + ": not a regular file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw WorldError(path + ": cannot open: " + std::strerror(errno));
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw WorldError(path + ": read error");

  const FileHeader h = parseHeader(bytes, path);
  checkId(h.id, path);
  checkResolution(h.res, path);
  if (h.size == 0 || h.data_offset >= bytes.size()) throw WorldError(path + ": empty map");
  StreamWalker walker(bytes.data() + h.data_offset, bytes.size() - h.data_offset, path);
  const std::size_t nodes = h.binary ? walker.walkBinary() : walker.walkFull();
  if (nodes != h.size) {
    throw WorldError(path + ": corrupted octree: header says " + std::to_string(h.size) +
                     " nodes, data holds " + std::to_string(nodes));
  }

  // The stream is sound: let OctoMap's own reader parse the whole file.
  std::istringstream stream(bytes);
  std::shared_ptr<octomap::OcTree> tree;
  if (h.binary) {
    tree = std::make_shared<octomap::OcTree>(h.res);
    if (!tree->readBinary(stream)) throw WorldError(path + ": OctoMap failed to read the file");
  } else {
    std::unique_ptr<octomap::AbstractOcTree> abstract(octomap::AbstractOcTree::read(stream));
    auto* octree = dynamic_cast<octomap::OcTree*>(abstract.get());
    if (octree == nullptr) throw WorldError(path + ": OctoMap failed to read the file");
    abstract.release();
    tree.reset(octree);
  }
  if (tree->size() != h.size) {
    throw WorldError(path + ": corrupted octree: read " + std::to_string(tree->size()) +
                     " nodes, expected " + std::to_string(h.size));
  }
  return tree;
}

void writeOctreeFile(const octomap::OcTree& tree, const std::string& path) {
  const bool full = hasExtension(path, ".ot");
  if (!full && !hasExtension(path, ".bt")) {
    throw WorldError(path + ": unknown octree file extension (use .bt or .ot)");
  }
  if (tree.size() == 0) throw WorldError(path + ": refusing to write an empty map");
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw WorldError(path + ": cannot open for writing: " + std::strerror(errno));
  const bool ok = full ? tree.write(out) : tree.writeBinaryConst(out);
  out.close();
  if (!ok || !out) throw WorldError(path + ": write failed");
}

OctomapMessage encodeOctomap(const octomap::OcTree& tree, bool binary) {
  // As octomap_msgs' binaryMapToMsg / fullMapToMsg.
  OctomapMessage msg;
  msg.binary = binary;
  msg.id = tree.getTreeType();
  msg.resolution = tree.getResolution();
  std::stringstream stream;
  if (binary) {
    tree.writeBinaryData(stream);
  } else {
    tree.writeData(stream);
  }
  if (!stream) throw WorldError("encodeOctomap: OctoMap failed to serialise the tree");
  const std::string bytes = stream.str();
  msg.data.assign(bytes.begin(), bytes.end());
  return msg;
}

std::shared_ptr<octomap::OcTree> decodeOctomap(const OctomapMessage& msg) {
  const std::string ctx = std::string("Octomap message (") + (msg.binary ? "binary" : "full") + ")";
  checkId(msg.id, ctx);
  checkResolution(msg.resolution, ctx);
  if (msg.data.empty()) throw WorldError(ctx + ": empty map (no data)");
  const char* bytes = reinterpret_cast<const char*>(msg.data.data());
  StreamWalker walker(bytes, msg.data.size(), ctx);
  const std::size_t nodes = msg.binary ? walker.walkBinary() : walker.walkFull();

  // As octomap_msgs' binaryMsgToMap / fullMsgToMap.
  auto tree = std::make_shared<octomap::OcTree>(msg.resolution);
  std::stringstream stream;
  stream.write(bytes, static_cast<std::streamsize>(msg.data.size()));
  if (msg.binary) {
    tree->readBinaryData(stream);
  } else {
    tree->readData(stream);
  }
  if (!stream || tree->size() != nodes) {
    throw WorldError(ctx + ": OctoMap failed to read the data");
  }
  return tree;
}

std::uint64_t countOccupiedVoxels(const octomap::OcTree& tree) {
  std::uint64_t count = 0;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (tree.isNodeOccupied(*it)) count += 1ull << (3 * (kTreeDepth - it.getDepth()));
  }
  return count;
}

std::vector<octomap::OcTreeKey> occupiedVoxelKeys(const octomap::OcTree& tree) {
  std::vector<octomap::OcTreeKey> keys;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    // A pruned leaf at depth d covers 2^(16-d) finest keys per axis starting at its key with the
    // low bits cleared.
    const unsigned span = 1u << (kTreeDepth - it.getDepth());
    const octomap::OcTreeKey k = it.getKey();
    const unsigned mask = ~(span - 1u);
    for (unsigned dx = 0; dx < span; ++dx) {
      for (unsigned dy = 0; dy < span; ++dy) {
        for (unsigned dz = 0; dz < span; ++dz) {
          keys.emplace_back((k[0] & mask) + dx, (k[1] & mask) + dy, (k[2] & mask) + dz);
        }
      }
    }
  }
  std::sort(keys.begin(), keys.end(), [](const octomap::OcTreeKey& a, const octomap::OcTreeKey& b) {
    if (a[0] != b[0]) return a[0] < b[0];
    if (a[1] != b[1]) return a[1] < b[1];
    return a[2] < b[2];
  });
  return keys;
}

}  // namespace world
}  // namespace humanoid_mldof
