// SPDX-License-Identifier: BSD-3-Clause
#include <cmath>
#include <cstring>
#include <limits>

#include "support/test_support.h"
#include "wsm/io/file_access.h"
#include "wsm/io/file_error.h"
#include "wsm/io/pcd.h"

namespace wsm::io {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// An organized 4 x 3 cloud with every attribute and two invalid points.
core::Cloud sample_cloud() {
  core::Cloud c = core::Cloud::organized(4, 3);
  c.colors.resize(12);
  c.normals.resize(12);
  c.intensities.resize(12);
  for (std::size_t i = 0; i < 12; ++i) {
    const auto f = static_cast<float>(i);
    c.positions[i] = {0.1f * f, -0.25f * f, 1.0f + 1e-3f * f};
    c.colors[i] = {static_cast<std::uint8_t>(i), static_cast<std::uint8_t>(255 - i), 7};
    c.normals[i] = Eigen::Vector3f(0, 0, 1);
    c.intensities[i] = 0.5f * f;
  }
  c.positions[5] = Eigen::Vector3f::Constant(kNaN);
  c.positions[11] = Eigen::Vector3f::Constant(kNaN);
  c.positions[7].y() = std::numeric_limits<float>::infinity();  // Inf survives every encoding
  c.intensities[3] = -std::numeric_limits<float>::infinity();
  c.T_cloud_sensor.translation() = Eigen::Vector3d(1, 2, 3);
  return c;
}

void expect_same(const core::Cloud& a, const core::Cloud& b) {
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.height, b.height);
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      const float x = a.positions[i][k], y = b.positions[i][k];
      if (std::isnan(x)) {
        EXPECT_TRUE(std::isnan(y)) << i;
      } else {
        EXPECT_EQ(x, y) << i;  // bit-exact: floats (and infinities) round-trip
      }
    }
  }
  EXPECT_EQ(a.colors, b.colors);
  EXPECT_EQ(a.normals, b.normals);
  EXPECT_EQ(a.intensities, b.intensities);
  EXPECT_LT((a.T_cloud_sensor.matrix() - b.T_cloud_sensor.matrix()).norm(), 1e-12);
}

class PcdRoundTrip : public testing::TestWithParam<PcdEncoding> {};

TEST_P(PcdRoundTrip, EveryEncodingRestoresTheCloud) {
  const core::Cloud c = sample_cloud();
  const std::string bytes = encode_pcd(c, {GetParam()});
  expect_same(c, parse_pcd(bytes, "mem.pcd"));
}

TEST_P(PcdRoundTrip, EmptyCloud) {
  const core::Cloud c;
  const core::Cloud back = parse_pcd(encode_pcd(c, {GetParam()}), "empty.pcd");
  EXPECT_TRUE(back.empty());
}

INSTANTIATE_TEST_SUITE_P(All, PcdRoundTrip,
                         testing::Values(PcdEncoding::ascii, PcdEncoding::binary,
                                         PcdEncoding::binary_compressed));

TEST(Pcd, WriteIsAtomicAndReadable) {
  test::ScratchDir dir;
  const auto path = dir / "c.pcd";
  write_pcd(path, sample_cloud());
  expect_same(sample_cloud(), read_pcd(path));
  // Only the output remains: the temporary was renamed over it.
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()), {}), 1);
}

TEST(Pcd, ConvertsEveryFieldTypeAndSkipsUnknownFields) {
  // x as double, y as int16, z as uint8, a 2-element unknown field, packed float rgb.
  float rgb_f;
  const std::uint32_t rgb = 0x00102030;
  std::memcpy(&rgb_f, &rgb, 4);
  const std::string text =
      "VERSION .7\nFIELDS x y z extra rgb\nSIZE 8 2 1 4 4\nTYPE F I U F F\nCOUNT 1 1 1 2 1\n"
      "WIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA ascii\n"
      "1.5 -3 200 9 9 " + std::to_string(rgb_f) + "\n-0.25 7 0 9 9 0\n";
  // std::to_string rounds the packed float, so compare the decoded colour of point 1 only
  // (packed 0 → black) and the converted coordinates of both.
  const core::Cloud c = parse_pcd(text, "types.pcd");
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c.positions[0], Eigen::Vector3f(1.5f, -3, 200));
  EXPECT_EQ(c.positions[1], Eigen::Vector3f(-0.25f, 7, 0));
  EXPECT_EQ(c.colors[1], (core::Rgb8{0, 0, 0}));
  EXPECT_EQ(c.field_names(), (std::vector<std::string>{"x", "y", "z", "rgb"}));
}

TEST(Pcd, BinaryPackedRgbFloatIsDecoded) {
  std::string text = "FIELDS x y z rgb\nSIZE 4 4 4 4\nTYPE F F F F\nWIDTH 1\nPOINTS 1\nDATA binary\n";
  const float xyz[3] = {1, 2, 3};
  const std::uint32_t rgb = 0x00AABBCC;
  text.append(reinterpret_cast<const char*>(xyz), 12);
  text.append(reinterpret_cast<const char*>(&rgb), 4);
  const core::Cloud c = parse_pcd(text, "rgb.pcd");
  EXPECT_EQ(c.colors.at(0), (core::Rgb8{0xAA, 0xBB, 0xCC}));
}

// ---- malformed input: each gets a FileError that names the file and the problem ------------

const std::string kHeader = "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nHEIGHT 1\nPOINTS 2\n";

TEST(PcdErrors, EmptyAndNonPcd) {
  EXPECT_THROW_WITH(parse_pcd("", "e.pcd"), FileError, "e.pcd: no DATA line");
  EXPECT_THROW_WITH(parse_pcd("hello world\n", "h.pcd"), FileError, "unknown header line 'hello world'");
}

TEST(PcdErrors, HeaderInconsistencies) {
  EXPECT_THROW_WITH(parse_pcd("FIELDS x y z\nSIZE 4 4\nTYPE F F F\nWIDTH 1\nDATA ascii\n0 0 0", "s.pcd"),
                    FileError, "SIZE does not list one size per field");
  EXPECT_THROW_WITH(parse_pcd("FIELDS x y z\nSIZE 4 4 3\nTYPE F F F\nWIDTH 1\nDATA ascii\n", "s.pcd"),
                    FileError, "SIZE 3 is not 1, 2, 4 or 8");
  EXPECT_THROW_WITH(parse_pcd("FIELDS x y z\nSIZE 4 4 4\nTYPE F F Q\nWIDTH 1\nDATA ascii\n", "t.pcd"),
                    FileError, "TYPE 'Q'");
  EXPECT_THROW_WITH(parse_pcd("FIELDS x y z\nSIZE 4 4 2\nTYPE F F F\nWIDTH 1\nDATA ascii\n", "t.pcd"),
                    FileError, "float of 2 bytes");
  EXPECT_THROW_WITH(parse_pcd("FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 3\nHEIGHT 2\nPOINTS 5\nDATA ascii\n", "p.pcd"),
                    FileError, "POINTS 5 is not WIDTH*HEIGHT = 3*2");
  EXPECT_THROW_WITH(parse_pcd("FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH -1\nDATA ascii\n", "w.pcd"),
                    FileError, "WIDTH has '-1'");
  EXPECT_THROW_WITH(parse_pcd(kHeader + "DATA zip\n", "d.pcd"), FileError, "DATA 'zip'");
  EXPECT_THROW_WITH(parse_pcd("FIELDS a b\nSIZE 4 4\nTYPE F F\nWIDTH 1\nDATA ascii\n1 2\n", "xyz.pcd"),
                    FileError, "has no x y z fields");
}

TEST(PcdErrors, AsciiValueProblems) {
  EXPECT_THROW_WITH(parse_pcd(kHeader + "DATA ascii\n1 2 3\n4 5\n", "a.pcd"), FileError, "ascii DATA");
  EXPECT_THROW_WITH(parse_pcd(kHeader + "DATA ascii\n1 2 3\n4 5 x\n", "a.pcd"), FileError, "value 'x'");
  EXPECT_THROW_WITH(parse_pcd(kHeader + "DATA ascii\n1 2 3\n4 5 6\n7\n", "a.pcd"), FileError,
                    "more values than POINTS 2");
}

TEST(PcdErrors, TruncatedBinary) {
  std::string bytes = kHeader + "DATA binary\n" + std::string(20, '\0');  // needs 24
  EXPECT_THROW_WITH(parse_pcd(bytes, "t.pcd"), FileError, "binary DATA is truncated");
}

TEST(PcdErrors, HugeHeaderCountsDoNotAllocate) {
  // 4e9 × 4e9 points: must be rejected from the file size, not attempted.
  const std::string h = "FIELDS x y z\nSIZE 8 8 8\nTYPE F F F\nWIDTH 4000000000\nHEIGHT 4000000000\n";
  EXPECT_THROW(parse_pcd(h + "DATA binary\n1234", "big.pcd"), FileError);
  EXPECT_THROW(parse_pcd(h + "DATA ascii\n1 2 3", "big.pcd"), FileError);
  EXPECT_THROW(parse_pcd(h + "DATA binary_compressed\n12345678", "big.pcd"), FileError);
  // A plausible size that the compressed block cannot expand to.
  std::string c = "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 100000000\nDATA binary_compressed\n";
  const std::uint32_t sizes[2] = {4, 1200000000u};
  c.append(reinterpret_cast<const char*>(sizes), 8);
  c.append("abcd");
  EXPECT_THROW_WITH(parse_pcd(c, "big.pcd"), FileError, "more than LZF can expand");
  EXPECT_THROW(parse_pcd("FIELDS x y z\nSIZE 8 8 8\nTYPE F F F\nCOUNT 1000000 1000000 1000000\n"
                         "WIDTH 1\nDATA binary\n", "big.pcd"), FileError);
}

TEST(PcdErrors, CompressedSizeWordsAndCorruptData) {
  const core::Cloud c = sample_cloud();
  const std::string good = encode_pcd(c, {PcdEncoding::binary_compressed});
  const std::size_t data = good.find("DATA binary_compressed\n") + 23;
  {
    std::string bad = good;
    bad.resize(data + 8 + 5);  // the LZF block is cut off
    EXPECT_THROW_WITH(parse_pcd(bad, "c.pcd"), FileError, "binary_compressed DATA is truncated");
  }
  {
    std::string bad = good;
    const std::uint32_t wrong = 12345;
    std::memcpy(bad.data() + data + 4, &wrong, 4);
    EXPECT_THROW_WITH(parse_pcd(bad, "c.pcd"), FileError, "unpacks to 12345 bytes");
  }
  {
    std::string bad = good;
    for (std::size_t i = data + 8; i < bad.size(); ++i) bad[i] = static_cast<char>(0xE0);
    EXPECT_THROW_WITH(parse_pcd(bad, "c.pcd"), FileError, "corrupt");
  }
  EXPECT_THROW_WITH(parse_pcd(kHeader + "DATA binary_compressed\n123", "c.pcd"), FileError, "no size words");
}

TEST(PcdErrors, MissingFile) {
  EXPECT_THROW_WITH(read_pcd("/nonexistent/x.pcd"), FileError, "/nonexistent/x.pcd: cannot open");
}

TEST(PcdErrors, InconsistentCloudIsNotWritten) {
  core::Cloud c = core::Cloud::unorganized(3);
  c.colors.resize(1);
  EXPECT_THROW(encode_pcd(c), std::invalid_argument);
}

// ---- the real PCL files in ../shared/data ---------------------------------------------------

TEST(PcdData, MugSceneMatchesItsDocumentedCounts) {
  WSM_REQUIRE_DATA(path, "pcl_table_scenes/table_scene_mug_stereo_textured.pcd");
  const core::Cloud c = read_pcd(path);
  EXPECT_EQ(c.width, 640u);
  EXPECT_EQ(c.height, 480u);
  EXPECT_EQ(c.count_finite(), 209280u);  // from the data README
  EXPECT_TRUE(c.has_colors());
  // VIEWPOINT 0 0 0 0 1 0 0: a rotation of pi about x.
  EXPECT_NEAR(c.T_cloud_sensor.linear()(1, 1), -1.0, 1e-12);
}

TEST(PcdData, EveryPcdInTheSharedDataReads) {
  WSM_REQUIRE_DATA(root, "");
  const std::pair<const char*, std::size_t> files[] = {
      {"pcl_table_scenes/milk.pcd", 13704},
      {"pcl_table_scenes/milk_color.pcd", 13704},
      {"pcl_table_scenes/milk_cartoon_all_small_clorox.pcd", 241407},
      {"pcl_uwa_chef_scene/rs1.pcd", 289541},
      {"pcl_uwa_chef_scene/chef.pcd", 5092},
  };
  for (const auto& [rel, finite] : files) {
    if (!std::filesystem::exists(root / rel)) continue;
    const core::Cloud c = read_pcd(root / rel);
    EXPECT_EQ(c.count_finite(), finite) << rel;
  }
  for (const auto& e : std::filesystem::directory_iterator(root / "pcl_kinect_grabber_frames")) {
    if (e.path().extension() != ".pcd") continue;
    const core::Cloud c = read_pcd(e.path());
    EXPECT_EQ(c.size(), 640u * 480u);
    EXPECT_GT(c.count_finite(), 260000u) << e.path();  // README: ~271k finite points
  }
}

TEST(PcdData, ChefNormalsAreUnitLength) {
  WSM_REQUIRE_DATA(path, "pcl_uwa_chef_scene/chef.pcd");
  const core::Cloud c = read_pcd(path);
  ASSERT_TRUE(c.has_normals());
  for (const auto& n : c.normals) {
    if (n.allFinite()) {
      EXPECT_NEAR(n.norm(), 1.0f, 1e-3f);
    }
  }
}

TEST(PcdData, MilkModelPointsAreScenePoints) {
  // Ground truth from the data README: milk.pcd was cut out of the scene, so every model point
  // coincides with a scene point (the identity pose).
  WSM_REQUIRE_DATA(model_path, "pcl_table_scenes/milk.pcd");
  WSM_REQUIRE_DATA(scene_path, "pcl_table_scenes/milk_cartoon_all_small_clorox.pcd");
  const core::Cloud model = read_pcd(model_path);
  const core::Cloud scene = read_pcd(scene_path);
  std::vector<Eigen::Vector3f> sorted;
  for (const auto& p : scene.positions) if (p.allFinite()) sorted.push_back(p);
  auto less = [](const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
    return std::tie(a.x(), a.y(), a.z()) < std::tie(b.x(), b.y(), b.z());
  };
  std::sort(sorted.begin(), sorted.end(), less);
  std::size_t found = 0;
  for (std::size_t i = 0; i < model.size(); i += 97) {
    found += std::binary_search(sorted.begin(), sorted.end(), model.positions[i], less) ? 1 : 0;
  }
  EXPECT_EQ(found, (model.size() + 96) / 97);
}

}  // namespace
}  // namespace wsm::io
