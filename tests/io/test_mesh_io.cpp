// SPDX-License-Identifier: BSD-3-Clause
#include "support/test_support.h"
#include "wsm/io/file_access.h"
#include "wsm/io/file_error.h"
#include "wsm/io/mesh_io.h"
#include "wsm/io/ply.h"

namespace wsm::io {
namespace {

TEST(MeshIo, ObjWrittenHereLoadsWithTheSameGeometry) {
  test::ScratchDir dir;
  // A unit square as an OBJ quad: Assimp must triangulate it into 2 triangles.
  write_file_atomic(dir / "sq.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n");
  const core::Mesh m = load_mesh(dir / "sq.obj", {.scale = 0.5});
  EXPECT_EQ(m.triangles.size(), 2u);
  const auto b = m.bounds();
  EXPECT_NEAR(b.max.x(), 0.5, 1e-6);  // scaled by 0.5
  ASSERT_TRUE(m.has_normals());
  EXPECT_NEAR(std::abs(m.normals[0].z()), 1.0f, 1e-5f);
}

TEST(MeshIo, Errors) {
  test::ScratchDir dir;
  EXPECT_THROW_WITH(load_mesh(dir / "none.obj"), FileError, "does not exist");
  write_file_atomic(dir / "junk.stl", "this is not a mesh at all");
  EXPECT_THROW(load_mesh(dir / "junk.stl"), FileError);
  write_file_atomic(dir / "points.obj", "v 0 0 0\nv 1 0 0\n");
  EXPECT_THROW(load_mesh(dir / "points.obj"), FileError);
  EXPECT_THROW_WITH(load_mesh(dir / "points.obj", {.scale = -1}), std::invalid_argument, "scale=-1");
}

TEST(MeshIoData, YcbObjWithMissingTextureStillLoads) {
  WSM_REQUIRE_DATA(path, "ycb_meshes_untextured/003_cracker_box_textured.obj");
  const core::Mesh m = load_mesh(path);
  EXPECT_EQ(m.triangles.size(), 16384u);  // the YCB google_16k meshes
  EXPECT_FALSE(m.uvs.empty());
  EXPECT_FALSE(m.has_texture());  // the PNG is not in the data set
  // The cracker box is 16 × 21 × 7 cm: its longest side is about 21 cm.
  const auto b = m.bounds();
  EXPECT_NEAR((b.max - b.min).maxCoeff(), 0.21, 0.01);
}

TEST(MeshIoData, PandaCollisionStlAndHandDae) {
  WSM_REQUIRE_DATA(stl, "robot_franka_panda/franka_ros/meshes/collision/link0.stl");
  WSM_REQUIRE_DATA(dae, "robot_franka_panda/franka_ros/meshes/visual/hand.dae");
  EXPECT_GT(load_mesh(stl).triangles.size(), 100u);
  const core::Mesh hand = load_mesh(dae);
  EXPECT_GT(hand.triangles.size(), 100u);
  // The Panda hand is about 20 cm wide.
  const auto b = hand.bounds();
  EXPECT_NEAR((b.max - b.min).maxCoeff(), 0.20, 0.03);
}

TEST(MeshIoData, AssimpAndThePlyReaderAgreeOnABopModel) {
  WSM_REQUIRE_DATA(path, "bop_lmo_scene2/models_eval/obj_000001.ply");
  const core::Mesh a = load_mesh(path, {.scale = 0.001});
  core::Mesh p = read_ply_mesh(path);
  p.scale(0.001f);
  EXPECT_EQ(a.triangles.size(), p.triangles.size());
  EXPECT_LT((a.bounds().min - p.bounds().min).norm(), 1e-6);
  EXPECT_LT((a.bounds().max - p.bounds().max).norm(), 1e-6);
}

}  // namespace
}  // namespace wsm::io
