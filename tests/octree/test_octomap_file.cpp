// SPDX-License-Identifier: BSD-3-Clause
// The .bt file read back by OctoMap itself (the reader octovis, RViz and MoveIt use): every
// leaf's state at its centre agrees, coarse leaves included.
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

#include "support/octree_eval.h"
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
