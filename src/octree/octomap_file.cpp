// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/octree/octomap_file.h"

#include <sstream>

#include "wsm/io/file_access.h"

namespace wsm::octree {

namespace {

bool is_inner(std::uint32_t e) { return (e & Octree::kInner) != 0; }

/// Nodes OctoMap would hold: the root and every child that is not unknown.
std::size_t count_nodes(const Octree& t, std::uint32_t e) {
  if (!is_inner(e)) return 1;
  std::size_t n = 1;
  for (auto c : t.blocks()[e & ~Octree::kInner]) {
    if (is_inner(c) || static_cast<CellState>(c) != CellState::unknown) n += count_nodes(t, c);
  }
  return n;
}

/// OctoMap's node record: two bytes (children 0-3, then 4-7), two bits per child from the low
/// bit: bit 2i alone = free leaf, bit 2i+1 alone = occupied leaf, both = inner node, neither =
/// unknown (absent); then the records of the inner children, in child order.
void write_node(const Octree& t, std::uint32_t e, std::string& out) {
  const auto& block = t.blocks()[e & ~Octree::kInner];
  unsigned char bytes[2] = {0, 0};
  for (unsigned i = 0; i < 8; ++i) {
    const std::uint32_t c = block[i];
    unsigned bits = 0;
    if (is_inner(c)) {
      bits = 3;
    } else if (static_cast<CellState>(c) == CellState::occupied) {
      bits = 2;
    } else if (static_cast<CellState>(c) == CellState::empty) {
      bits = 1;
    }
    bytes[i / 4] = static_cast<unsigned char>(bytes[i / 4] | (bits << (2 * (i % 4))));
  }
  out.push_back(static_cast<char>(bytes[0]));
  out.push_back(static_cast<char>(bytes[1]));
  for (auto c : block) {
    if (is_inner(c)) write_node(t, c, out);
  }
}

}  // namespace

std::string to_octomap_bt(const Octree& tree) {
  // A root that is a single leaf has no binary record: OctoMap stores a tree of one free or
  // occupied node only as an inner root, so an unknown root is the empty tree and a known
  // one is written as a root whose eight children share its state.
  std::string data;
  std::size_t nodes = 0;
  const std::uint32_t root = tree.root();
  if (is_inner(root)) {
    nodes = count_nodes(tree, root);
    write_node(tree, root, data);
  } else if (static_cast<CellState>(root) != CellState::unknown) {
    nodes = 9;
    const unsigned bits = static_cast<CellState>(root) == CellState::occupied ? 2u : 1u;
    unsigned char byte = 0;
    for (unsigned i = 0; i < 4; ++i) byte = static_cast<unsigned char>(byte | (bits << (2 * i)));
    data.push_back(static_cast<char>(byte));
    data.push_back(static_cast<char>(byte));
  }
  std::ostringstream header;
  header.precision(17);
  header << "# Octomap OcTree binary file\n"
         << "# written by wsm (multi-resolution obstacle octree)\n"
         << "id OcTree\n"
         << "size " << nodes << "\n"
         << "res " << tree.resolution() << "\n"
         << "data\n";
  return header.str() + data;
}

void write_octomap_bt(const Octree& tree, const std::filesystem::path& path) {
  io::write_file_atomic(path, to_octomap_bt(tree));
}

}  // namespace wsm::octree
