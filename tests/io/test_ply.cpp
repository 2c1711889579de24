// SPDX-License-Identifier: BSD-3-Clause
#include <nlohmann/json.hpp>

#include "support/test_support.h"
#include "wsm/io/file_access.h"
#include "wsm/io/file_error.h"
#include "wsm/io/ply.h"

namespace wsm::io {
namespace {

// A tetrahedron with every vertex attribute.
core::Mesh tetrahedron() {
  core::Mesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  m.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  m.normals = {{-1, -1, -1}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  m.colors = {{255, 0, 0}, {0, 255, 0}, {0, 0, 255}, {9, 8, 7}};
  m.uvs = {{0, 0}, {1, 0}, {0, 1}, {0.5f, 0.5f}};
  return m;
}

class PlyRoundTrip : public testing::TestWithParam<PlyFormat> {};

TEST_P(PlyRoundTrip, MeshRestored) {
  const core::Mesh m = tetrahedron();
  const PlyData d = parse_ply(encode_ply(m, {GetParam()}), "t.ply");
  EXPECT_EQ(d.format, GetParam());
  EXPECT_EQ(d.mesh.vertices, m.vertices);
  EXPECT_EQ(d.mesh.triangles, m.triangles);
  EXPECT_EQ(d.mesh.normals, m.normals);
  EXPECT_EQ(d.mesh.colors, m.colors);
  EXPECT_EQ(d.mesh.uvs, m.uvs);
}

TEST_P(PlyRoundTrip, CloudWithIntensityRestored) {
  core::Cloud c = core::Cloud::unorganized(3);
  c.positions = {{1, 2, 3}, {4, 5, 6}, {-1, -2, -3.5f}};
  c.intensities = {0.25f, 1, 2};
  const core::Cloud back = ply_to_cloud(parse_ply(encode_ply(c, {GetParam()}), "c.ply"));
  EXPECT_EQ(back.positions, c.positions);
  EXPECT_EQ(back.intensities, c.intensities);
  EXPECT_EQ(back.width, 3u);
}

INSTANTIATE_TEST_SUITE_P(All, PlyRoundTrip,
                         testing::Values(PlyFormat::ascii, PlyFormat::binary_little_endian,
                                         PlyFormat::binary_big_endian));

TEST(Ply, QuadsAreFanTriangulatedAndOtherElementsSkipped) {
  const std::string text =
      "ply\nformat ascii 1.0\ncomment a quad\nelement vertex 4\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
      "element range_grid 2\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n1 0\n0\n";
  const PlyData d = parse_ply(text, "quad.ply");
  ASSERT_EQ(d.mesh.triangles.size(), 2u);
  EXPECT_EQ(d.mesh.triangles[0], (std::array<std::uint32_t, 3>{0, 1, 2}));
  EXPECT_EQ(d.mesh.triangles[1], (std::array<std::uint32_t, 3>{0, 2, 3}));
}

TEST(Ply, FloatColoursAreScaledToBytes) {
  const std::string text =
      "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
      "property float red\nproperty float green\nproperty float blue\nend_header\n0 0 0 1 0.5 0\n";
  EXPECT_EQ(parse_ply(text, "c.ply").mesh.colors.at(0), (core::Rgb8{255, 128, 0}));
}

// ---- malformed input ------------------------------------------------------------------------

const std::string kVertexHeader =
    "ply\nformat binary_little_endian 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
    "property float z\n";

TEST(PlyErrors, HeaderProblems) {
  EXPECT_THROW_WITH(parse_ply("", "e.ply"), FileError, "e.ply: does not start with 'ply'");
  EXPECT_THROW_WITH(parse_ply("ply\nformat ascii 1.0\nelement vertex 1\n", "h.ply"), FileError, "no end_header");
  EXPECT_THROW_WITH(parse_ply("ply\nformat zip 1.0\nend_header\n", "f.ply"), FileError, "unknown format 'zip'");
  EXPECT_THROW_WITH(parse_ply("ply\nformat ascii 1.0\nelement vertex 1\nproperty quad x\nend_header\n", "t.ply"),
                    FileError, "unknown property type 'quad'");
  EXPECT_THROW_WITH(parse_ply("ply\nformat ascii 1.0\nproperty float x\nend_header\n", "p.ply"), FileError,
                    "property before any element");
  EXPECT_THROW_WITH(parse_ply("ply\nformat ascii 1.0\nelement vertex 1\nproperty float a\nend_header\n1\n", "x.ply"),
                    FileError, "no x y z");
  EXPECT_THROW_WITH(parse_ply("ply\nformat ascii 1.0\nelement face 0\nend_header\n", "v.ply"), FileError,
                    "face element comes before the vertex element");
}

TEST(PlyErrors, CountsThatCannotFitAreRejectedBeforeAllocating) {
  const std::string h = "ply\nformat binary_little_endian 1.0\nelement vertex 1000000000000\nproperty float x\n"
                        "property float y\nproperty float z\nend_header\n";
  EXPECT_THROW_WITH(parse_ply(h + "abcdefgh", "big.ply"), FileError, "cannot fit");
}

TEST(PlyErrors, HugeElementWithoutPropertiesIsSkippedAtOnce) {
  // Regression (found by fuzz_ply): an element with no properties and a count near 2^40 takes
  // no bytes; it must not be iterated over.
  const std::string text = "ply\nformat ascii 1.0\nelement junk 1000000000000\nelement vertex 1\nproperty float x\n"
                           "property float y\nproperty float z\nend_header\n1 2 3\n";
  const PlyData d = parse_ply(text, "junk.ply");
  ASSERT_EQ(d.mesh.vertices.size(), 1u);
  EXPECT_EQ(d.mesh.vertices[0], Eigen::Vector3f(1, 2, 3));
}

TEST(PlyErrors, TruncatedAndExtraData) {
  EXPECT_THROW_WITH(parse_ply(kVertexHeader + "end_header\n" + std::string(20, '\0'), "t.ply"), FileError,
                    "cannot fit");
  std::string body(24, '\0');
  EXPECT_NO_THROW(parse_ply(kVertexHeader + "end_header\n" + body, "ok.ply"));
  EXPECT_THROW_WITH(parse_ply(kVertexHeader + "end_header\n" + body + "xyz", "x.ply"), FileError,
                    "data after the last element");
  const std::string ascii = "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
                            "property float z\nend_header\n1 2 3\n4 5\n";
  EXPECT_THROW(parse_ply(ascii, "a.ply"), FileError);
  EXPECT_THROW_WITH(parse_ply(ascii.substr(0, ascii.size() - 5) + "4 five 6\n", "a.ply"), FileError,
                    "'five' is not a number");
}

TEST(PlyErrors, FaceIndicesOutsideTheVerticesAndCorruptListLengths) {
  const std::string h = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                        "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                        "0 0 0\n1 0 0\n0 1 0\n";
  EXPECT_NO_THROW(parse_ply(h + "3 0 1 2\n", "ok.ply"));
  EXPECT_THROW_WITH(parse_ply(h + "3 0 1 3\n", "i.ply"), FileError, "refers to vertex 3");
  EXPECT_THROW_WITH(parse_ply(h + "3 0 1 -1\n", "i.ply"), FileError, "refers to vertex -1");
  EXPECT_THROW(parse_ply(h + "200 0 1 2\n", "l.ply"), FileError);
}

// ---- the real files in ../shared/data -------------------------------------------------------

TEST(PlyData, StanfordRangeScanSkipsItsRangeGrid) {
  WSM_REQUIRE_DATA(path, "stanford_bunny/data/bun000.ply");
  const core::Cloud c = read_ply_cloud(path);
  EXPECT_EQ(c.size(), 40256u);  // "element vertex 40256" in the file's header
  EXPECT_EQ(c.count_finite(), c.size());
  // The bunny is about 15 cm tall: the scan's vertical extent is between 10 and 20 cm.
  const auto b = c.bounds();
  EXPECT_GT(b.max.y() - b.min.y(), 0.10);
  EXPECT_LT(b.max.y() - b.min.y(), 0.20);
}

TEST(PlyData, ZipperedBunnyMesh) {
  WSM_REQUIRE_DATA(path, "stanford_bunny/reconstruction/bun_zipper_res4.ply");
  const PlyData d = parse_ply(read_file(path), path.string());
  EXPECT_EQ(d.mesh.vertices.size(), 453u);
  EXPECT_EQ(d.mesh.triangles.size(), 948u);
  EXPECT_EQ(d.intensities.size(), 453u);
  EXPECT_NO_THROW(d.mesh.check_consistent("bunny"));
}

TEST(PlyData, BopModelsMatchTheirModelsInfo) {
  // models_info.json gives each model's bounding box in mm: the ground truth for the reader.
  WSM_REQUIRE_DATA(info_path, "bop_lmo_scene2/models/models_info.json");
  const nlohmann::json info = nlohmann::json::parse(read_file(info_path));
  for (const char* folder : {"models", "models_eval"}) {
    for (const auto& [key, v] : info.items()) {
      const std::string name = "obj_" + std::string(6 - key.size(), '0') + key + ".ply";
      const auto path = info_path.parent_path().parent_path() / folder / name;
      if (!std::filesystem::exists(path)) continue;
      const core::Mesh m = read_ply_mesh(path);
      EXPECT_NO_THROW(m.check_consistent(name.c_str()));
      EXPECT_FALSE(m.triangles.empty()) << name;
      const auto b = m.bounds();
      const double tol = std::string(folder) == "models" ? 1e-3 : 1.0;  // decimated: ~1 mm off
      EXPECT_NEAR(b.min.x(), v["min_x"].get<double>(), tol) << folder << "/" << name;
      EXPECT_NEAR(b.min.z(), v["min_z"].get<double>(), tol) << folder << "/" << name;
      EXPECT_NEAR(b.max.y() - b.min.y(), v["size_y"].get<double>(), 2 * tol) << folder << "/" << name;
      if (std::string(folder) == "models") {
        EXPECT_TRUE(m.has_normals() && m.has_colors()) << name;
      }
    }
  }
}

}  // namespace
}  // namespace wsm::io
