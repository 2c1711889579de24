// SPDX-License-Identifier: BSD-3-Clause
// The .bt file read back by OctoMap itself (the reader octovis, RViz and MoveIt use): every
// leaf's state at its centre agrees, coarse leaves included. The reader, from_octomap_bt,
// against the writer (round trips), hand-built files whose leaves follow from the format, files
// OctoMap wrote, and malformed input.
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <filesystem>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "support/octree_eval.h"
#include "support/test_support.h"
#include "wsm/io/file_access.h"
#include "wsm/io/file_error.h"
#include "wsm/octree/octomap_file.h"

#ifdef WSM_HAVE_OCTOMAP
#include <octomap/OcTree.h>
#endif

namespace wsm::octree {
namespace {

Octree sample_tree() {
  render::Renderer renderer;
  const sim::Scene scene = sim::generate_scene({.seed = 3, .known_objects = 1, .clutter_objects = 4});
  sim::SceneRenderer sr(renderer, scene);
  const auto views = test::simulate_octree_views(sr, scene, 2, 0.9, 0.8, 5);
  OctreeBuilder b(OctreeParams{}, LocalitySphere{scene.target().T_world_object.translation(), 0.3});
  for (const auto& v : views) b.add_view(v.view);
  return b.build();
}

TEST(OctomapFile, HeaderAndEmptyTree) {
  const std::string unknown = to_octomap_bt(Octree(0.05));
  EXPECT_EQ(unknown.rfind("# Octomap OcTree binary file\n", 0), 0u);
  EXPECT_NE(unknown.find("\nid OcTree\nsize 0\nres 0.05"), std::string::npos);
  EXPECT_EQ(unknown.substr(unknown.size() - 5), "data\n");
}

#ifdef WSM_HAVE_OCTOMAP
TEST(OctomapFile, OctomapReadsEveryLeafBack) {
  const Octree tree = sample_tree();
  ASSERT_GT(tree.counts().occupied, 100u);
  ASSERT_GT(tree.counts().empty, 100u);
  std::istringstream in(to_octomap_bt(tree));
  octomap::OcTree om(0.1);
  ASSERT_TRUE(om.readBinary(in));
  EXPECT_DOUBLE_EQ(om.getResolution(), tree.resolution());
  std::size_t checked = 0;
  tree.for_each_leaf(CellState::occupied | CellState::empty | CellState::unknown, [&](const Cell& c) {
    if (c.depth < 4) return;  // the huge unknown cells around the world
    const octomap::OcTreeNode* n = om.search(c.centre.x(), c.centre.y(), c.centre.z());
    if (c.state == CellState::unknown) {
      EXPECT_EQ(n, nullptr);
    } else {
      ASSERT_NE(n, nullptr);
      EXPECT_EQ(om.isNodeOccupied(n), c.state == CellState::occupied);
    }
    ++checked;
  });
  EXPECT_GT(checked, 1000u);
  // The same number of leaves: nothing was expanded or merged.
  std::size_t om_leaves = 0;
  for (auto it = om.begin_leafs(); it != om.end_leafs(); ++it) ++om_leaves;
  EXPECT_EQ(om_leaves, tree.counts().occupied + tree.counts().empty);
}

TEST(OctomapFile, WritesAFile) {
  const Octree tree(0.02, CellState::empty);
  const auto path = std::filesystem::temp_directory_path() / "wsm_test_octree.bt";
  write_octomap_bt(tree, path);
  octomap::OcTree om(0.1);
  ASSERT_TRUE(om.readBinary(path.string()));
  const octomap::OcTreeNode* n = om.search(1.0, 2.0, 3.0);
  ASSERT_NE(n, nullptr);
  EXPECT_FALSE(om.isNodeOccupied(n));
  std::filesystem::remove(path);
}
#else
TEST(OctomapFile, OctomapReadsEveryLeafBack) { GTEST_SKIP() << "liboctomap-dev is not installed"; }
#endif

}  // namespace
}  // namespace wsm::octree

namespace wsm::octree {
namespace {

TEST(OctomapFile, SameTreeAtAnyThreadCount) {
  render::Renderer renderer;
  const sim::Scene scene = sim::generate_scene({.seed = 4, .known_objects = 1, .clutter_objects = 4});
  sim::SceneRenderer sr(renderer, scene);
  const auto views = test::simulate_octree_views(sr, scene, 2, 0.9, 0.8, 6);
  std::string files[2];
  for (int k = 0; k < 2; ++k) {
    OctreeParams p;
    p.threads = k + 1;
    OctreeBuilder b(p, LocalitySphere{scene.target().T_world_object.translation(), 0.4});
    for (const auto& v : views) b.add_view(v.view);
    files[k] = to_octomap_bt(b.build());
  }
  EXPECT_GT(files[0].size(), 1000u);
  EXPECT_EQ(files[0], files[1]);
}

}  // namespace
}  // namespace wsm::octree

namespace wsm::octree {
namespace {

const StateMask kAll = CellState::occupied | CellState::empty | CellState::unknown;

/// The leaves of `got` in `states` are those of `want`: same order, depth, centre and state.
testing::AssertionResult same_leaves(const Octree& want, const Octree& got, StateMask states) {
  const auto a = want.leaves(states), b = got.leaves(states);
  if (a.size() != b.size()) {
    return testing::AssertionFailure() << a.size() << " leaves expected, " << b.size()
                                       << " read (state mask " << int{states.bits} << ")";
  }
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].depth != b[i].depth || a[i].state != b[i].state || a[i].centre != b[i].centre) {
      return testing::AssertionFailure()
             << "leaf " << i << " of " << a.size() << " (state mask " << int{states.bits}
             << "): expected " << to_string(a[i].state) << " at depth " << a[i].depth << " centre "
             << a[i].centre.transpose() << ", read " << to_string(b[i].state) << " at depth "
             << b[i].depth << " centre " << b[i].centre.transpose();
    }
  }
  return testing::AssertionSuccess() << a.size() << " leaves equal";
}

/// A .bt file as OctoMap writes it (AbstractOccupancyOcTree::writeBinaryConst's header).
std::string bt_file(std::string_view size, std::string_view res, std::string_view data,
                    std::string_view id = "OcTree") {
  std::string s = "# Octomap OcTree binary file\n";
  s += "# (feel free to add / change comments, but leave the first line as it is!)\n#\n";
  s += "id " + std::string(id) + "\nsize " + std::string(size) + "\nres " + std::string(res) +
       "\ndata\n";
  return s + std::string(data);
}

std::string bytes(std::initializer_list<unsigned> v) {
  std::string s;
  for (unsigned b : v) s.push_back(static_cast<char>(b));
  return s;
}

// The tiny tree: root children 0 occupied (code 2 in bits 0-1), 1 free (code 1 in bits 2-3),
// 2 inner (code 3 in bits 4-5), 3-7 absent: 0x02 | 0x04 | 0x30 = 0x36, 0x00. Child 2's record:
// only child 7 occupied (code 2 in bits 14-15): 0x00, 0x80. Nodes: root + 3 + 1 = 5.
const std::string kTinyData = bytes({0x36, 0x00, 0x00, 0x80});

TEST(OctomapRead, ReadsTheBuiltTreeBack) {
  const Octree tree = sample_tree();
  ASSERT_GT(tree.counts().occupied, 100u);
  ASSERT_GT(tree.counts().empty, 100u);
  const std::string file = to_octomap_bt(tree);
  const Octree back = from_octomap_bt(file, "sample.bt");
  EXPECT_EQ(back.resolution(), tree.resolution());
  EXPECT_EQ(back.inner_nodes(), tree.inner_nodes());
  EXPECT_EQ(back.counts().occupied, tree.counts().occupied);
  EXPECT_EQ(back.counts().empty, tree.counts().empty);
  EXPECT_EQ(back.counts().unknown, tree.counts().unknown);
  // Each mask walks the tree pruned by the block summaries: a summary missing a state would
  // drop that state's leaves below it.
  EXPECT_TRUE(same_leaves(tree, back, kAll));
  EXPECT_TRUE(same_leaves(tree, back, CellState::occupied));
  EXPECT_TRUE(same_leaves(tree, back, CellState::empty));
  EXPECT_TRUE(same_leaves(tree, back, CellState::unknown));
  EXPECT_TRUE(same_leaves(tree, back, CellState::occupied | CellState::unknown));
  // Point and box queries around the target agree (boxes also prune by summaries).
  const Eigen::Vector3d c = tree.leaves(CellState::occupied).front().centre;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 20000; ++i) {
    const Eigen::Vector3d p = c + Eigen::Vector3d(u(rng), u(rng), u(rng));
    ASSERT_EQ(back.state_at(p), tree.state_at(p)) << p.transpose();
  }
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d lo = c + Eigen::Vector3d(u(rng), u(rng), u(rng));
    const Eigen::AlignedBox3d box(lo, lo + Eigen::Vector3d::Constant(0.05 + 0.1 * (u(rng) + 1)));
    for (StateMask m : {StateMask(CellState::occupied), StateMask(CellState::empty),
                        StateMask(CellState::unknown)}) {
      EXPECT_EQ(back.any_in_box(box, m), tree.any_in_box(box, m));
      EXPECT_EQ(back.cells_in_box(box, m).size(), tree.cells_in_box(box, m).size());
    }
  }
  // Written again, the same bytes.
  EXPECT_EQ(to_octomap_bt(back), file);
}

TEST(OctomapRead, SingleLeafTrees) {
  // The writer gives an unknown root no data (size 0) and a known root as eight children of
  // its state; both read back as the one root leaf.
  for (CellState s : {CellState::unknown, CellState::empty, CellState::occupied}) {
    const Octree back = from_octomap_bt(to_octomap_bt(Octree(0.02, s)), "root.bt");
    EXPECT_EQ(back.resolution(), 0.02);
    EXPECT_EQ(back.inner_nodes(), 0u);
    EXPECT_EQ(back.root(), static_cast<std::uint32_t>(s));
    EXPECT_EQ(back.state_at(Eigen::Vector3d(1, -2, 3)), s);
  }
}

TEST(OctomapRead, HandBuiltTinyTree) {
  // res 0.5: the root cube has edge 0.5 · 2^16 = 32768 m centred on the origin, depth-1 cells
  // 16384 m. Child i takes the upper half in x when bit 0 is set, y bit 1, z bit 2.
  const Octree t = from_octomap_bt(bt_file("5", "0.5", kTinyData), "tiny.bt");
  EXPECT_EQ(t.resolution(), 0.5);
  EXPECT_EQ(t.inner_nodes(), 2u);
  const auto occ = t.cell_at(Eigen::Vector3d(-1, -1, -1));  // root child 0
  ASSERT_TRUE(occ);
  EXPECT_EQ(occ->state, CellState::occupied);
  EXPECT_EQ(occ->depth, 1);
  EXPECT_EQ(occ->size_m, 16384.0);
  EXPECT_EQ(occ->centre, Eigen::Vector3d(-8192, -8192, -8192));
  EXPECT_EQ(t.state_at(Eigen::Vector3d(1, -1, -1)), CellState::empty);  // child 1
  // Child 2 spans x, z in [-16384, 0), y in [0, 16384); its child 7 the upper half of each.
  const auto deep = t.cell_at(Eigen::Vector3d(-1, 8193, -1));
  ASSERT_TRUE(deep);
  EXPECT_EQ(deep->state, CellState::occupied);
  EXPECT_EQ(deep->depth, 2);
  EXPECT_EQ(deep->centre, Eigen::Vector3d(-4096, 12288, -4096));
  EXPECT_EQ(t.state_at(Eigen::Vector3d(-10000, 1, -10000)), CellState::unknown);  // 2's child 0
  EXPECT_EQ(t.state_at(Eigen::Vector3d(1, 1, 1)), CellState::unknown);            // root child 7
  // Leaves: occupied 2 (one at each depth), empty 1, unknown 5 at depth 1 + 7 at depth 2.
  EXPECT_EQ(t.counts().occupied, 2u);
  EXPECT_EQ(t.counts().empty, 1u);
  EXPECT_EQ(t.counts().unknown, 12u);
  EXPECT_EQ(t.leaves(CellState::occupied).size(), 2u);  // through the summaries
  const std::string again = to_octomap_bt(t);
  EXPECT_EQ(again.substr(again.size() - 4), kTinyData);
  EXPECT_NE(again.find("\nsize 5\n"), std::string::npos);
}

/// Records down to a finest cell at [0, res)³: the root's child 7 (the positive octant), then
/// child 0 at every depth; `last` is the record of the depth-15 node.
std::string chain_to_finest(const std::string& last) {
  std::string d = bytes({0x00, 0xC0});                                // root: child 7 inner
  for (int depth = 1; depth < 15; ++depth) d += bytes({0x03, 0x00});  // child 0 inner
  return d + last;
}

TEST(OctomapRead, FinestDepthAndBelow) {
  // 16 records, each adding one node to the root: size 17.
  const Octree t =
      from_octomap_bt(bt_file("17", "0.01", chain_to_finest(bytes({0x02, 0x00}))), "deep.bt");
  const auto c = t.cell_at(Eigen::Vector3d(0.005, 0.005, 0.005));
  ASSERT_TRUE(c);
  EXPECT_EQ(c->state, CellState::occupied);
  EXPECT_EQ(c->depth, Octree::kMaxDepth);
  EXPECT_NEAR(c->size_m, 0.01, 1e-15);
  EXPECT_EQ(t.state_at(Eigen::Vector3d(0.015, 0.005, 0.005)), CellState::unknown);
  EXPECT_EQ(t.inner_nodes(), 16u);
  // The depth-15 node gives its child (a finest cell) children of its own: corrupt.
  EXPECT_THROW_WITH(
      (void)from_octomap_bt(bt_file("18", "0.01", chain_to_finest(bytes({0x03, 0x00, 0x02, 0x00}))),
                            "deep.bt"),
      io::FileError,
      "deep.bt: the node record at data byte 30 gives children to a cell at depth 16");
}

TEST(OctomapRead, HeaderVariants) {
  const Octree want = from_octomap_bt(bt_file("5", "0.5", kTinyData), "tiny.bt");
  // OctoMap's deprecated id "1".
  EXPECT_TRUE(same_leaves(want, from_octomap_bt(bt_file("5", "0.5", kTinyData, "1"), "a"), kAll));
  // Comments, an unknown keyword, blank lines, CRLF, extra spaces; a later line overrides.
  const std::string loose =
      "# Octomap OcTree binary file\r\n# comment\r\n\r\nres 9\r\nid OcTree\r\n  size   5 \r\n"
      "res 0.5\r\nfoo bar baz\r\ndata\r\n" +
      kTinyData;
  const Octree l = from_octomap_bt(loose, "loose.bt");
  EXPECT_EQ(l.resolution(), 0.5);
  EXPECT_TRUE(same_leaves(want, l, kAll));
  // OctoMap's header-less first format: int32 3, float64 resolution, uint32 size, little-endian.
  std::string legacy = bytes({3, 0, 0, 0});
  const auto res_bits = std::bit_cast<std::uint64_t>(0.5);
  for (int i = 0; i < 8; ++i) legacy.push_back(static_cast<char>((res_bits >> (8 * i)) & 0xffu));
  legacy += bytes({5, 0, 0, 0}) + kTinyData;
  const Octree g = from_octomap_bt(legacy, "legacy.bt");
  EXPECT_EQ(g.resolution(), 0.5);
  EXPECT_TRUE(same_leaves(want, g, kAll));
}

TEST(OctomapRead, MalformedInputIsAFileError) {
  using io::FileError;
  EXPECT_THROW_WITH((void)from_octomap_bt("", "bad.bt"), FileError, "bad.bt: is empty");
  EXPECT_THROW_WITH((void)from_octomap_bt("# Octomap OcTree binary file\n", "bad.bt"), FileError,
                    "bad.bt: the header ends without a 'data' line");
  EXPECT_THROW_WITH(
      (void)from_octomap_bt("# Octomap OcTree binary file\nid OcTree\nsize 5\nres 0.5\n", "bad.bt"),
      FileError, "without a 'data' line");
  EXPECT_THROW_WITH((void)from_octomap_bt(bt_file("5", "0.5", ""), "bad.bt"), FileError,
                    "bad.bt: the header says size 5 but 0 bytes of data hold at most 1 nodes");
  EXPECT_THROW_WITH((void)from_octomap_bt(bt_file("5", "0.5", kTinyData.substr(0, 3)), "bad.bt"),
                    FileError, "bad.bt: the tree data is truncated: a node record at data byte 2");
  EXPECT_THROW_WITH((void)from_octomap_bt(bt_file("1", "0.5", ""), "bad.bt"), FileError,
                    "truncated");
  const std::string sample = to_octomap_bt(sample_tree());
  for (std::size_t cut : {std::size_t{1}, std::size_t{2}, std::size_t{1000}}) {
    EXPECT_THROW_WITH((void)from_octomap_bt(sample.substr(0, sample.size() - cut), "cut.bt"),
                      FileError, "truncated");
  }
  for (const char* res : {"nan", "-nan", "inf", "-1", "0", "-0"}) {
    EXPECT_THROW_WITH((void)from_octomap_bt(bt_file("5", res, kTinyData), "bad.bt"), FileError,
                      "must be finite and > 0");
  }
  for (const char* res : {"", "abc", "0.5m", "1e999", "0.5 0.5"}) {
    EXPECT_THROW_WITH((void)from_octomap_bt(bt_file("5", res, kTinyData), "bad.bt"), FileError,
                      "is not a finite number");
  }
  EXPECT_THROW_WITH((void)from_octomap_bt(bt_file("5", "0.5", kTinyData, "ColorOcTree"), "bad.bt"),
                    FileError, "bad.bt: id 'ColorOcTree' is not OcTree");
  EXPECT_THROW_WITH((void)from_octomap_bt(bt_file("5", "0.5", kTinyData, ""), "bad.bt"), FileError,
                    "id '' is not OcTree");
  const std::string head = "# Octomap OcTree binary file\n";
  EXPECT_THROW_WITH((void)from_octomap_bt(head + "size 5\nres 0.5\ndata\n" + kTinyData, "bad.bt"),
                    FileError, "no 'id' line");
  EXPECT_THROW_WITH((void)from_octomap_bt(head + "id OcTree\nres 0.5\ndata\n" + kTinyData, "b"),
                    FileError, "no 'size' line");
  EXPECT_THROW_WITH((void)from_octomap_bt(head + "id OcTree\nsize 5\ndata\n" + kTinyData, "b"),
                    FileError, "no 'res' line");
  EXPECT_THROW_WITH((void)from_octomap_bt("# Octomap OcTree file\nid OcTree\n", "x.ot"), FileError,
                    "x.ot: is an OctoMap .ot file");
  EXPECT_THROW_WITH((void)from_octomap_bt("id OcTree\nsize 5\nres 0.5\ndata\n", "bad.bt"),
                    FileError, "the first line must start with");
  // Sizes: not a count, beyond 64 bits, beyond what the data can hold, or not the nodes read.
  for (const char* size : {"-1", "5.0", "x", "+5"}) {
    EXPECT_THROW_WITH((void)from_octomap_bt(bt_file(size, "0.5", kTinyData), "bad.bt"), FileError,
                      "is not a node count");
  }
  EXPECT_THROW_WITH(
      (void)from_octomap_bt(bt_file("99999999999999999999999", "0.5", kTinyData), "bad.bt"),
      FileError, "is too large");
  EXPECT_THROW_WITH((void)from_octomap_bt(bt_file("4000000000", "0.5", kTinyData), "bad.bt"),
                    FileError, "4 bytes of data hold at most 17 nodes");
  EXPECT_THROW_WITH((void)from_octomap_bt(bt_file("6", "0.5", kTinyData), "bad.bt"), FileError,
                    "bad.bt: the header says size 6 but the data holds 5 nodes");
  EXPECT_THROW_WITH((void)from_octomap_bt(bt_file("4", "0.5", kTinyData), "bad.bt"), FileError,
                    "the data holds 5 nodes");
  // Trailing bytes.
  EXPECT_THROW_WITH((void)from_octomap_bt(bt_file("5", "0.5", kTinyData + "\n"), "bad.bt"),
                    FileError, "bad.bt: the data goes on for 1 bytes after the tree's last node");
  EXPECT_THROW_WITH((void)from_octomap_bt(bt_file("0", "0.5", "xy"), "bad.bt"), FileError,
                    "size 0 (an empty tree) but 2 bytes of data follow");
  // Legacy header with a bad resolution.
  std::string legacy = bytes({3, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0xf0, 0xbf, 5, 0, 0, 0});  // -1.0
  EXPECT_THROW_WITH((void)from_octomap_bt(legacy + kTinyData, "old.bt"), FileError,
                    "old.bt: resolution -1 must be finite and > 0");
  // Random bytes (fixed seed): not a .bt file.
  std::mt19937 rng(11);
  std::string noise(4096, '\0');
  for (char& ch : noise) ch = static_cast<char>(rng() & 0xffu);
  EXPECT_THROW_WITH((void)from_octomap_bt(noise, "noise.bt"), FileError, "noise.bt: ");
}

TEST(OctomapRead, CorruptDataEndsInATreeOrAFileError) {
  // Random data under a valid header, and random bytes changed in a real file: every input
  // either reads as a consistent tree or throws FileError (no crash, hang or other exception).
  std::mt19937 rng(5);
  std::size_t read = 0, refused = 0;
  auto attempt = [&](const std::string& file) {
    try {
      const Octree t = from_octomap_bt(file, "fuzz.bt");
      const StateCounts n = t.counts();
      EXPECT_EQ(t.leaves(kAll).size(), n.occupied + n.empty + n.unknown);
      ++read;
    } catch (const io::FileError&) {
      ++refused;
    }
  };
  for (int k = 0; k < 300; ++k) {
    std::string data(rng() % 64, '\0');
    for (char& ch : data) ch = static_cast<char>(rng() & 0xffu);
    attempt(bt_file(std::to_string(rng() % 200), "0.1", data));
  }
  const std::string sample = to_octomap_bt(from_octomap_bt(bt_file("5", "0.5", kTinyData), "t"));
  const std::string big = to_octomap_bt(sample_tree());
  for (int k = 0; k < 300; ++k) {
    std::string f = (k % 2) ? big : sample;
    for (int j = 0; j < 3; ++j) f[rng() % f.size()] = static_cast<char>(rng() & 0xffu);
    attempt(f);
  }
  EXPECT_EQ(read + refused, 600u);
  EXPECT_GT(refused, 300u);  // random data sections nearly all fail: size, truncation, leftovers
}

TEST(OctomapRead, ReadsAFile) {
  const test::ScratchDir dir;
  const Octree tree = from_octomap_bt(bt_file("5", "0.5", kTinyData), "tiny.bt");
  write_octomap_bt(tree, dir / "tiny.bt");
  const Octree back = read_octomap_bt(dir / "tiny.bt");
  EXPECT_TRUE(same_leaves(tree, back, kAll));
  const auto missing = dir / "missing.bt";
  try {
    (void)read_octomap_bt(missing);
    ADD_FAILURE() << "no FileError for a missing file";
  } catch (const io::FileError& e) {
    EXPECT_EQ(e.file(), missing.string());
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos) << e.what();
  }
  // A malformed file is named by its path.
  io::write_file_atomic(dir / "bad.bt", bt_file("6", "0.5", kTinyData));
  try {
    (void)read_octomap_bt(dir / "bad.bt");
    ADD_FAILURE() << "no FileError for a malformed file";
  } catch (const io::FileError& e) {
    EXPECT_EQ(e.file(), (dir / "bad.bt").string());
  }
}

#ifdef WSM_HAVE_OCTOMAP
TEST(OctomapRead, ReadsWhatOctomapWrites) {
  // A tree made in OctoMap itself, independent of the writer: rays from a camera to a wall of
  // points give free space and occupied cells, which writeBinary prunes to coarse leaves.
  octomap::OcTree om(0.05);
  octomap::Pointcloud cloud;
  for (double x = -0.5; x <= 0.5; x += 0.02) {
    for (double z = -0.3; z <= 0.4; z += 0.02)
      cloud.push_back(static_cast<float>(x), 1.5f, static_cast<float>(z));
  }
  om.insertPointCloud(cloud, octomap::point3d(0.1f, 0.0f, 0.05f));
  std::ostringstream out;
  ASSERT_TRUE(om.writeBinary(out));
  const Octree t = from_octomap_bt(out.str(), "octomap.bt");
  EXPECT_DOUBLE_EQ(t.resolution(), 0.05);
  std::size_t om_occupied = 0, om_free = 0;
  for (auto it = om.begin_leafs(); it != om.end_leafs(); ++it) {
    const bool occ = om.isNodeOccupied(*it);
    (occ ? om_occupied : om_free)++;
    const Eigen::Vector3d p(it.getX(), it.getY(), it.getZ());
    const auto c = t.cell_at(p);
    ASSERT_TRUE(c) << p.transpose();
    EXPECT_EQ(c->state, occ ? CellState::occupied : CellState::empty) << p.transpose();
    EXPECT_NEAR(c->size_m, it.getSize(), 1e-9) << p.transpose();
  }
  EXPECT_GT(om_occupied, 100u);
  EXPECT_GT(om_free, 100u);
  EXPECT_EQ(t.counts().occupied, om_occupied);
  EXPECT_EQ(t.counts().empty, om_free);
  EXPECT_EQ(t.state_at(Eigen::Vector3d(0, 3, 0)), CellState::unknown);  // behind the wall
  // And our tree read back by OctoMap, written by OctoMap, read by us: the same leaves.
  const Octree tree = sample_tree();
  std::istringstream in(to_octomap_bt(tree));
  octomap::OcTree om2(0.1);
  ASSERT_TRUE(om2.readBinary(in));
  std::ostringstream out2;
  ASSERT_TRUE(om2.writeBinary(out2));
  EXPECT_TRUE(same_leaves(tree, from_octomap_bt(out2.str(), "octomap2.bt"), kAll));
}
#endif

}  // namespace
}  // namespace wsm::octree
