// SPDX-License-Identifier: BSD-3-Clause
// The .glb writer against the glTF 2.0 specification: the file is parsed back by a minimal reader
// written here from the specification (§4.4 GLB layout, §3.6 buffers / views / accessors), not
// by wsm code, and loaded by Assimp as an independent glTF implementation.
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <assimp/Importer.hpp>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "support/test_support.h"
#include "wsm/io/file_access.h"
#include "wsm/io/file_error.h"
#include "wsm/io/gltf.h"

namespace wsm::io {
namespace {

using nlohmann::json;

// --- A minimal independent GLB reader -----------------------------------------------------------

struct Glb {
  json doc;
  std::string bin;  // the BIN chunk, empty when absent
};

std::uint32_t u32_at(const std::string& b, std::size_t at) {
  if (at + 4 > b.size()) throw std::runtime_error("read past the end at " + std::to_string(at));
  std::uint32_t v = 0;
  for (int k = 3; k >= 0; --k)
    v = (v << 8) | static_cast<unsigned char>(b[at + static_cast<std::size_t>(k)]);
  return v;
}

// Parses the container (spec §4.4): header, then a JSON chunk and an optional BIN chunk, each
// 4-byte aligned. Throws std::runtime_error on any violation.
Glb parse_glb(const std::string& b) {
  auto need = [](bool ok, const std::string& what) {
    if (!ok) throw std::runtime_error(what);
  };
  need(b.size() >= 20, "shorter than a header and a chunk header");
  need(b.compare(0, 4, "glTF") == 0, "magic is not glTF");
  need(u32_at(b, 4) == 2, "version is not 2");
  need(u32_at(b, 8) == b.size(), "header length is not the file size");
  const std::uint32_t json_len = u32_at(b, 12);
  need(json_len % 4 == 0, "JSON chunk length is not a multiple of 4");
  need(b.compare(16, 4, "JSON") == 0, "first chunk is not JSON");
  need(20 + std::size_t{json_len} <= b.size(), "JSON chunk is truncated");
  const std::string text = b.substr(20, json_len);
  // Padding is spaces (0x20), which JSON parsing skips as whitespace.
  need(text.find('\0') == std::string::npos, "JSON chunk holds a NUL (padding must be spaces)");
  Glb g;
  g.doc = json::parse(text);
  std::size_t at = 20 + json_len;
  if (at < b.size()) {
    const std::uint32_t bin_len = u32_at(b, at);
    need(bin_len % 4 == 0, "BIN chunk length is not a multiple of 4");
    need(b.compare(at + 4, 4, std::string("BIN\0", 4)) == 0, "second chunk is not BIN");
    need(at + 8 + bin_len == b.size(), "BIN chunk does not end the file");
    g.bin = b.substr(at + 8, bin_len);
    const std::size_t declared = g.doc.at("buffers").at(0).at("byteLength").get<std::size_t>();
    // §4.4.3.2: the buffer may be up to 3 bytes shorter than the (padded) chunk.
    need(declared <= bin_len && declared + 3 >= bin_len,
         "buffer byteLength does not fit the BIN chunk");
  }
  return g;
}

int components(const std::string& type) {
  if (type == "SCALAR") return 1;
  if (type == "VEC2") return 2;
  if (type == "VEC3") return 3;
  if (type == "VEC4") return 4;
  throw std::runtime_error("unexpected accessor type " + type);
}

// An accessor's elements, every component as double (normalized integers mapped to [0, 1]).
std::vector<std::vector<double>> read_accessor(const Glb& g, int index) {
  const json& acc = g.doc.at("accessors").at(static_cast<std::size_t>(index));
  const json& view = g.doc.at("bufferViews").at(acc.at("bufferView").get<std::size_t>());
  const int ctype = acc.at("componentType").get<int>();
  const int n = components(acc.at("type").get<std::string>());
  const std::size_t csize = ctype == 5126 || ctype == 5125 ? 4
                            : ctype == 5123                ? 2
                            : ctype == 5121                ? 1
                                                           : 0;
  if (csize == 0) throw std::runtime_error("unexpected componentType " + std::to_string(ctype));
  const std::size_t elem = csize * static_cast<std::size_t>(n);
  const std::size_t stride = view.value("byteStride", elem);
  const std::size_t view_offset = view.value("byteOffset", std::size_t{0});
  const std::size_t view_length = view.at("byteLength").get<std::size_t>();
  const std::size_t offset = view_offset + acc.value("byteOffset", std::size_t{0});
  const std::size_t count = acc.at("count").get<std::size_t>();
  if (view_offset + view_length > g.bin.size()) throw std::runtime_error("view past the buffer");
  if (count > 0 && offset + (count - 1) * stride + elem > view_offset + view_length) {
    throw std::runtime_error("accessor past its view");
  }
  const bool normalized = acc.value("normalized", false);
  std::vector<std::vector<double>> out(count, std::vector<double>(static_cast<std::size_t>(n)));
  for (std::size_t i = 0; i < count; ++i) {
    for (std::size_t c = 0; c < static_cast<std::size_t>(n); ++c) {
      const std::size_t at = offset + i * stride + c * csize;
      const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(g.bin[at + k]); };
      double v = 0;
      if (ctype == 5126) {
        float f = 0;
        const std::uint32_t bits = u32_at(g.bin, at);
        std::memcpy(&f, &bits, 4);
        v = f;
      } else if (ctype == 5125) {
        v = u32_at(g.bin, at);
      } else if (ctype == 5123) {
        v = byte(0) | (byte(1) << 8);
        if (normalized) v /= 65535.0;
      } else {
        v = byte(0);
        if (normalized) v /= 255.0;
      }
      out[i][c] = v;
    }
  }
  return out;
}

std::vector<std::vector<double>> as_rows(const std::vector<Eigen::Vector3f>& v) {
  std::vector<std::vector<double>> rows;
  for (const auto& p : v) rows.push_back({p.x(), p.y(), p.z()});
  return rows;
}

const json& node_named(const Glb& g, const std::string& name) {
  for (const json& n : g.doc.at("nodes")) {
    if (n.value("name", "") == name) return n;
  }
  throw std::runtime_error("no node named " + name);
}

const json& primitive_of(const Glb& g, const json& node) {
  return g.doc.at("meshes").at(node.at("mesh").get<std::size_t>()).at("primitives").at(0);
}

// --- Scenes with known content ------------------------------------------------------------------

// The axis-aligned box [1, 2] x [-1, 0] x [0.5, 1.5]: vertex k has x = 1 + bit 0 of k,
// y = -1 + bit 1, z = 0.5 + bit 2; two counter-clockwise (seen from outside) triangles per face.
std::vector<Eigen::Vector3f> cube_positions() {
  std::vector<Eigen::Vector3f> v;
  for (int k = 0; k < 8; ++k) {
    v.emplace_back(1.0f + float(k & 1), -1.0f + float((k >> 1) & 1), 0.5f + float((k >> 2) & 1));
  }
  return v;
}
const std::vector<std::uint32_t> kCubeIndices = {
    0, 2, 1, 1, 2, 3,  // z = 0.5 (-z face)
    4, 5, 6, 5, 7, 6,  // z = 1.5 (+z)
    0, 1, 4, 1, 5, 4,  // y = -1 (-y)
    2, 6, 3, 3, 6, 7,  // y = 0 (+y)
    0, 4, 2, 2, 4, 6,  // x = 1 (-x)
    1, 3, 5, 3, 7, 5,  // x = 2 (+x)
};

const std::vector<Eigen::Vector3f> kLinePositions = {
    {0, 0, 0}, {0.5f, 0, 0}, {0.5f, 0, 0}, {0.5f, 0.25f, 0.125f}};
const std::vector<Eigen::Vector3f> kPointPositions = {
    {0.1f, 0.2f, 0.3f}, {-0.1f, 0, 2}, {3, -4, 0.5f}};
const std::vector<std::array<std::uint8_t, 3>> kPointColors = {
    {255, 0, 0}, {0, 128, 0}, {10, 20, 30}};
const std::vector<Eigen::Vector3f> kInstanceTranslations = {
    {0, 0, 0}, {0.01f, 0, 0}, {0, 0.02f, 0.03f}, {-1, -2, -3}};
const std::vector<Eigen::Vector3f> kInstanceScales = {
    {1, 1, 1}, {2, 2, 2}, {0.5f, 1, 1}, {1, 1, 3}};

// nodes: 0 group (no mesh), 1 the cube (child of 0, translated by (1, 2, 3)), 2 lines, 3 coloured
// points, 4 the instanced cube.
GltfScene reference_scene() {
  GltfScene s;
  GltfNode group;
  group.name = "group:model";
  group.layer = "model";
  group.extras = {{"source", "test"}};
  s.nodes.push_back(group);

  GltfNode cube;
  cube.name = "mesh:cube";
  cube.layer = "objects";
  cube.positions = cube_positions();
  cube.indices = kCubeIndices;
  cube.material.rgba = {1.0f, 0.25f, 0.0f, 1.0f};
  cube.material.name = "red";
  cube.T_parent_node.topRightCorner<3, 1>() = Eigen::Vector3d(1, 2, 3);
  cube.parent = 0;
  s.nodes.push_back(cube);

  GltfNode lines;
  lines.name = "path:tcp";
  lines.layer = "paths";
  lines.primitive = GltfPrimitive::lines;
  lines.positions = kLinePositions;
  lines.material.unlit = true;
  s.nodes.push_back(lines);

  GltfNode points;
  points.name = "points:cloud";
  points.layer = "points";
  points.primitive = GltfPrimitive::points;
  points.positions = kPointPositions;
  points.colors = kPointColors;
  points.material.unlit = true;
  s.nodes.push_back(points);

  GltfNode boxes;
  boxes.name = "octree:occupied:10mm";
  boxes.layer = "octree";
  boxes.positions = cube_positions();
  boxes.indices = kCubeIndices;
  boxes.material = {{0.2f, 0.4f, 1.0f, 0.5f}, true, true, "octree"};
  boxes.instance_translations = kInstanceTranslations;
  boxes.instance_scales = kInstanceScales;
  s.nodes.push_back(boxes);
  s.extras = {{"wsm_version", "test"}};
  return s;
}

// --- 1. A scene with every primitive, read back independently and by Assimp ---------------------

TEST(GltfWrite, ReferenceSceneReadsBackBySpecification) {
  const std::string bytes = encode_glb(reference_scene());
  Glb g;
  ASSERT_NO_THROW(g = parse_glb(bytes));
  const json& doc = g.doc;
  EXPECT_EQ(doc.at("asset").at("version"), "2.0");
  EXPECT_EQ(doc.at("asset").at("generator"), "wsm");
  EXPECT_EQ(doc.at("asset").at("extras").at("wsm_version"), "test");
  EXPECT_EQ(doc.at("scenes").at(doc.at("scene").get<std::size_t>()).at("nodes"), json::array({0}));

  // The root (glTF node 0) holds the top-level nodes 0, 2, 3, 4 (glTF 1, 3, 4, 5); the cube
  // (glTF 2) is a child of the group (glTF 1), which has no mesh.
  ASSERT_EQ(doc.at("nodes").size(), 6u);
  const json& root = doc.at("nodes").at(0);
  EXPECT_EQ(root.at("name"), "wsm_world");
  EXPECT_EQ(root.at("children"), json::array({1, 3, 4, 5}));
  const json& group = node_named(g, "group:model");
  EXPECT_EQ(group.at("children"), json::array({2}));
  EXPECT_FALSE(group.contains("mesh"));
  EXPECT_EQ(group.at("extras"), (json{{"layer", "model"}, {"source", "test"}}));

  // Extensions: both used, neither required (a reader without instancing must still load).
  ASSERT_TRUE(doc.contains("extensionsUsed"));
  EXPECT_EQ(doc.at("extensionsUsed").size(), 2u);
  for (const char* ext : {"KHR_materials_unlit", "EXT_mesh_gpu_instancing"}) {
    EXPECT_NE(std::find(doc.at("extensionsUsed").begin(), doc.at("extensionsUsed").end(), ext),
              doc.at("extensionsUsed").end())
        << ext;
  }
  EXPECT_FALSE(doc.contains("extensionsRequired"));

  // Buffer views start 4-aligned; vertex attribute and index views carry their targets.
  for (const json& v : doc.at("bufferViews")) {
    EXPECT_EQ(v.value("byteOffset", 0u) % 4, 0u) << v;
    EXPECT_EQ(v.at("buffer"), 0);
  }
  const auto target_of = [&](int accessor) {
    const json& acc = doc.at("accessors").at(static_cast<std::size_t>(accessor));
    return doc.at("bufferViews").at(acc.at("bufferView").get<std::size_t>()).value("target", 0);
  };

  // The cube: 8 vertices with min (1, -1, 0.5) and max (2, 0, 1.5) by construction, 36 indices
  // that fit uint16, translated by (1, 2, 3) in its parent (column-major matrix elements 12..14).
  const json& cube = node_named(g, "mesh:cube");
  EXPECT_EQ(cube.at("extras"), (json{{"layer", "objects"}}));
  const json& m = cube.at("matrix");
  ASSERT_EQ(m.size(), 16u);
  EXPECT_EQ(m, json::array({1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 1, 2, 3, 1}));
  const json& tri = primitive_of(g, cube);
  EXPECT_EQ(tri.value("mode", 4), 4);
  const int pos = tri.at("attributes").at("POSITION").get<int>();
  const json& pos_acc = doc.at("accessors").at(static_cast<std::size_t>(pos));
  EXPECT_EQ(pos_acc.at("componentType"), 5126);
  EXPECT_EQ(pos_acc.at("type"), "VEC3");
  EXPECT_EQ(pos_acc.at("count"), 8);
  EXPECT_EQ(pos_acc.at("min"), json::array({1.0, -1.0, 0.5}));
  EXPECT_EQ(pos_acc.at("max"), json::array({2.0, 0.0, 1.5}));
  EXPECT_EQ(read_accessor(g, pos), as_rows(cube_positions()));
  EXPECT_EQ(target_of(pos), 34962);
  const int idx = tri.at("indices").get<int>();
  EXPECT_EQ(doc.at("accessors").at(static_cast<std::size_t>(idx)).at("componentType"), 5123);
  EXPECT_EQ(target_of(idx), 34963);
  std::vector<std::vector<double>> expected_idx;
  for (std::uint32_t i : kCubeIndices) expected_idx.push_back({double(i)});
  EXPECT_EQ(read_accessor(g, idx), expected_idx);
  const json& red = doc.at("materials").at(tri.at("material").get<std::size_t>());
  EXPECT_EQ(red.at("pbrMetallicRoughness").at("baseColorFactor"),
            json::array({1.0, 0.25, 0.0, 1.0}));
  EXPECT_EQ(red.at("name"), "red");
  EXPECT_FALSE(red.contains("extensions"));
  EXPECT_FALSE(red.contains("alphaMode"));

  // Lines: non-indexed, mode 1, the 4 endpoints; unlit material; no matrix (identity).
  const json& lines = node_named(g, "path:tcp");
  EXPECT_FALSE(lines.contains("matrix"));
  EXPECT_EQ(lines.at("extras").at("layer"), "paths");
  const json& line_prim = primitive_of(g, lines);
  EXPECT_EQ(line_prim.at("mode"), 1);
  EXPECT_FALSE(line_prim.contains("indices"));
  const int line_pos = line_prim.at("attributes").at("POSITION").get<int>();
  EXPECT_EQ(read_accessor(g, line_pos), as_rows(kLinePositions));
  EXPECT_EQ(doc.at("accessors").at(static_cast<std::size_t>(line_pos)).at("max"),
            json::array({0.5, 0.25, 0.125}));
  EXPECT_TRUE(doc.at("materials")
                  .at(line_prim.at("material").get<std::size_t>())
                  .at("extensions")
                  .contains("KHR_materials_unlit"));

  // Points: mode 0 with COLOR_0 as normalized bytes: colour / 255, alpha 1.
  const json& points = node_named(g, "points:cloud");
  const json& point_prim = primitive_of(g, points);
  EXPECT_EQ(point_prim.at("mode"), 0);
  EXPECT_EQ(read_accessor(g, point_prim.at("attributes").at("POSITION").get<int>()),
            as_rows(kPointPositions));
  const int col = point_prim.at("attributes").at("COLOR_0").get<int>();
  const json& col_acc = doc.at("accessors").at(static_cast<std::size_t>(col));
  EXPECT_EQ(col_acc.at("componentType"), 5121);
  EXPECT_EQ(col_acc.at("normalized"), true);
  EXPECT_EQ(target_of(col), 34962);
  const auto colors = read_accessor(g, col);
  ASSERT_EQ(colors.size(), kPointColors.size());
  for (std::size_t i = 0; i < colors.size(); ++i) {
    ASSERT_GE(colors[i].size(), 3u);
    for (std::size_t c = 0; c < 3; ++c) EXPECT_DOUBLE_EQ(colors[i][c], kPointColors[i][c] / 255.0);
    if (colors[i].size() == 4) {
      EXPECT_DOUBLE_EQ(colors[i][3], 1.0);
    }
  }
  // The two unlit materials (lines, points) are identical, so they share one entry.
  EXPECT_EQ(line_prim.at("material"), point_prim.at("material"));

  // Instanced boxes: TRANSLATION and SCALE are the inputs; the mesh itself is the cube.
  const json& boxes = node_named(g, "octree:occupied:10mm");
  const json& inst = boxes.at("extensions").at("EXT_mesh_gpu_instancing").at("attributes");
  const int tr = inst.at("TRANSLATION").get<int>();
  EXPECT_EQ(doc.at("accessors").at(static_cast<std::size_t>(tr)).at("count"), 4);
  EXPECT_EQ(read_accessor(g, tr), as_rows(kInstanceTranslations));
  EXPECT_EQ(read_accessor(g, inst.at("SCALE").get<int>()), as_rows(kInstanceScales));
  EXPECT_EQ(read_accessor(g, primitive_of(g, boxes).at("attributes").at("POSITION").get<int>()),
            as_rows(cube_positions()));
  const json& blue =
      doc.at("materials").at(primitive_of(g, boxes).at("material").get<std::size_t>());
  EXPECT_EQ(blue.at("alphaMode"), "BLEND");
  EXPECT_EQ(blue.at("doubleSided"), true);
  EXPECT_EQ(blue.at("pbrMetallicRoughness").at("baseColorFactor"),
            json::array({double{0.2f}, double{0.4f}, 1.0, 0.5}));
}

// Assimp's glTF 2 importer (5.2) as a second, independent reader. It ignores
// EXT_mesh_gpu_instancing (the boxes come out as one cube). The extension is only "used"
// because the spec lets readers refuse files that require an extension they lack (three.js
// does); Assimp 5.2.5 happens not to enforce extensionsRequired, so this test cannot show that
// part, which the reader test above checks instead (no extensionsRequired). Assimp imports
// lines and points primitives as line / point meshes, so those are checked too.
TEST(GltfWrite, AssimpLoadsTheReferenceScene) {
  const test::ScratchDir dir;
  const auto path = dir / "scene.glb";
  write_glb(path, reference_scene());
  Assimp::Importer importer;
  const aiScene* s = importer.ReadFile(path.string(), aiProcess_ValidateDataStructure);
  ASSERT_NE(s, nullptr) << importer.GetErrorString();
  const auto mesh_named = [&](const std::string& name) -> const aiMesh* {
    for (unsigned i = 0; i < s->mNumMeshes; ++i) {
      if (name == s->mMeshes[i]->mName.C_Str()) return s->mMeshes[i];
    }
    return nullptr;
  };
  const aiMesh* cube = mesh_named("mesh:cube");
  ASSERT_NE(cube, nullptr);
  const std::vector<Eigen::Vector3f> truth = cube_positions();
  ASSERT_EQ(cube->mNumVertices, truth.size());
  for (unsigned i = 0; i < cube->mNumVertices; ++i) {
    const aiVector3D& v = cube->mVertices[i];
    EXPECT_EQ(Eigen::Vector3f(v.x, v.y, v.z), truth[i]) << "vertex " << i;
  }
  ASSERT_EQ(cube->mNumFaces, 12u);
  for (unsigned f = 0; f < cube->mNumFaces; ++f) {
    ASSERT_EQ(cube->mFaces[f].mNumIndices, 3u);
    for (unsigned k = 0; k < 3; ++k)
      EXPECT_EQ(cube->mFaces[f].mIndices[k], kCubeIndices[3 * f + k]);
  }
  // The node's matrix: Assimp's aiMatrix4x4 is row-major, a4 b4 c4 the translation.
  const aiNode* node = s->mRootNode->FindNode("mesh:cube");
  ASSERT_NE(node, nullptr);
  EXPECT_EQ(node->mTransformation.a4, 1.0f);
  EXPECT_EQ(node->mTransformation.b4, 2.0f);
  EXPECT_EQ(node->mTransformation.c4, 3.0f);
  ASSERT_NE(node->mParent, nullptr);
  EXPECT_STREQ(node->mParent->mName.C_Str(), "group:model");

  const aiMesh* boxes = mesh_named("octree:occupied:10mm");
  ASSERT_NE(boxes, nullptr);
  EXPECT_EQ(boxes->mNumVertices, 8u);
  const aiMesh* lines = mesh_named("path:tcp");
  ASSERT_NE(lines, nullptr);
  EXPECT_EQ(lines->mPrimitiveTypes, unsigned{aiPrimitiveType_LINE});
  EXPECT_EQ(lines->mNumFaces, 2u);
  const aiMesh* points = mesh_named("points:cloud");
  ASSERT_NE(points, nullptr);
  EXPECT_EQ(points->mPrimitiveTypes, unsigned{aiPrimitiveType_POINT});
  ASSERT_EQ(points->mNumVertices, kPointPositions.size());
  for (unsigned i = 0; i < points->mNumVertices; ++i) {
    const aiVector3D& v = points->mVertices[i];
    EXPECT_EQ(Eigen::Vector3f(v.x, v.y, v.z), kPointPositions[i]) << "point " << i;
  }
}

TEST(GltfWrite, IndexComponentTypeFollowsTheLargestIndex) {
  // uint16 reserves 65535 (spec §3.7.2.1), so 65534 is the largest index it may hold.
  for (const std::uint32_t top : {65534u, 65535u, 70000u}) {
    GltfScene s;
    GltfNode n;
    n.name = "points";
    n.primitive = GltfPrimitive::points;
    n.positions.resize(top + 1, Eigen::Vector3f::Zero());
    n.positions.back() = {1, 2, 3};
    n.indices = {0, top, 7};
    s.nodes.push_back(n);
    const Glb g = parse_glb(encode_glb(s));
    const int idx = primitive_of(g, g.doc.at("nodes").at(1)).at("indices").get<int>();
    EXPECT_EQ(g.doc.at("accessors").at(static_cast<std::size_t>(idx)).at("componentType"),
              top < 65535 ? 5123 : 5125)
        << top;
    EXPECT_EQ(read_accessor(g, idx), (std::vector<std::vector<double>>{{0}, {double(top)}, {7}}));
  }
}

TEST(GltfWrite, ManyInstancesGoToTheBinChunkOnly) {
  // 500k instance translations: 6 MB of BIN, while the JSON stays a few hundred bytes.
  constexpr std::size_t kCount = 500'000;
  GltfScene s;
  GltfNode n;
  n.name = "octree:occupied:10mm";
  n.positions = cube_positions();
  n.indices = kCubeIndices;
  n.instance_translations.resize(kCount);
  for (std::size_t i = 0; i < kCount; ++i) {
    n.instance_translations[i] = {0.01f * float(i % 100), 0.01f * float((i / 100) % 100),
                                  0.01f * float(i / 10000)};
  }
  s.nodes.push_back(n);
  const std::string bytes = encode_glb(s);
  EXPECT_LT(u32_at(bytes, 12), 4096u) << "JSON chunk length";
  const Glb g = parse_glb(bytes);
  const json& inst =
      g.doc.at("nodes").at(1).at("extensions").at("EXT_mesh_gpu_instancing").at("attributes");
  EXPECT_FALSE(inst.contains("SCALE"));
  const auto tr = read_accessor(g, inst.at("TRANSLATION").get<int>());
  ASSERT_EQ(tr.size(), kCount);
  // Instance 499999: (0.01 * 99, 0.01 * 99, 0.01 * 49).
  EXPECT_EQ(tr.back(), (std::vector<double>{0.01f * 99.0f, 0.01f * 99.0f, 0.01f * 49.0f}));
}

TEST(GltfWrite, ExtensionsListedOnlyWhenUsed) {
  GltfScene s;
  GltfNode n;
  n.name = "plane:table";
  n.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  n.normals = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
  s.nodes.push_back(n);
  const Glb g = parse_glb(encode_glb(s));
  EXPECT_FALSE(g.doc.contains("extensionsUsed"));
  EXPECT_FALSE(g.doc.contains("extensionsRequired"));
  const json& prim = primitive_of(g, g.doc.at("nodes").at(1));
  EXPECT_EQ(read_accessor(g, prim.at("attributes").at("NORMAL").get<int>()), as_rows(n.normals));
  EXPECT_FALSE(g.doc.at("nodes").at(1).contains("extras"));  // no layer, no extras
}

TEST(GltfWrite, ChildrenMayPrecedeTheirParents) {
  GltfScene s;
  s.nodes.resize(3);
  s.nodes[0].name = "grandchild";
  s.nodes[0].parent = 1;
  s.nodes[1].name = "child";
  s.nodes[1].parent = 2;
  s.nodes[2].name = "top";
  const Glb g = parse_glb(encode_glb(s));
  EXPECT_EQ(g.doc.at("nodes").at(0).at("children"), json::array({3}));
  EXPECT_EQ(node_named(g, "top").at("children"), json::array({2}));
  EXPECT_EQ(node_named(g, "child").at("children"), json::array({1}));
  EXPECT_FALSE(node_named(g, "grandchild").contains("children"));
  EXPECT_FALSE(g.doc.contains("meshes"));
  EXPECT_TRUE(g.bin.empty());
}

// --- 2. Bad inputs, unwritable paths, the empty scene -------------------------------------------

// A valid one-node scene for the error cases to break: a triangle with normals, colours and two
// instances.
GltfScene valid_scene() {
  GltfScene s;
  GltfNode n;
  n.name = "bad";
  n.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  n.normals = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
  n.colors = {{1, 2, 3}, {4, 5, 6}, {7, 8, 9}};
  n.indices = {0, 1, 2};
  n.instance_translations = {{0, 0, 0}, {1, 1, 1}};
  n.instance_scales = {{1, 1, 1}, {2, 2, 2}};
  s.nodes.push_back(n);
  GltfNode other;
  other.name = "other";
  s.nodes.push_back(other);
  return s;
}

TEST(GltfWrite, InvalidInputsThrowNamingNodeAndField) {
  ASSERT_NO_THROW(parse_glb(encode_glb(valid_scene())));
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  struct Case {
    const char* expected;
    std::function<void(GltfScene&)> breaks;
  };
  const std::vector<Case> cases = {
      {"positions[1]=(1, nan, 0) is not finite",
       [&](GltfScene& s) { s.nodes[0].positions[1].y() = nan; }},
      {"normals[2]=(0, inf", [&](GltfScene& s) { s.nodes[0].normals[2].y() = inf; }},
      {"instance_translations[1]",
       [&](GltfScene& s) { s.nodes[0].instance_translations[1].z() = nan; }},
      {"instance_scales[0]", [&](GltfScene& s) { s.nodes[0].instance_scales[0].x() = -inf; }},
      {"normals has 2 entries, must be 0 or one per position (3)",
       [](GltfScene& s) { s.nodes[0].normals.pop_back(); }},
      {"colors has 4 entries",
       [](GltfScene& s) {
         s.nodes[0].colors.push_back({0, 0, 0});
       }},
      {"instance_scales has 1 entries",
       [](GltfScene& s) { s.nodes[0].instance_scales.pop_back(); }},
      {"indices[2]=3 is out of range (3 positions)",
       [](GltfScene& s) { s.nodes[0].indices[2] = 3; }},
      {"triangles index count 4 is not a multiple of 3",
       [](GltfScene& s) { s.nodes[0].indices.push_back(0); }},
      {"triangles vertex count (non-indexed) 4 is not a multiple of 3",
       [](GltfScene& s) {
         s.nodes[1].positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
       }},
      {"lines index count 3 is not a multiple of 2",
       [](GltfScene& s) { s.nodes[0].primitive = GltfPrimitive::lines; }},
      {"nodes[0] 'bad': parent=2 is out of range", [](GltfScene& s) { s.nodes[0].parent = 2; }},
      {"parent=-2 is out of range", [](GltfScene& s) { s.nodes[0].parent = -2; }},
      {"parent=0 is the node itself", [](GltfScene& s) { s.nodes[0].parent = 0; }},
      {"closes a cycle of parents",
       [](GltfScene& s) {
         s.nodes[0].parent = 1;
         s.nodes[1].parent = 0;
       }},
      {"nodes[0] 'bad': T_parent_node is not finite",
       [](GltfScene& s) { s.nodes[0].T_parent_node(1, 3) = std::nan(""); }},
      {"T_parent_node's last row is not 0 0 0 1",
       [](GltfScene& s) { s.nodes[0].T_parent_node(3, 0) = 0.5; }},
      {"material.rgba[3]=1.5 is outside [0, 1]",
       [](GltfScene& s) { s.nodes[0].material.rgba[3] = 1.5f; }},
      {"material.rgba[0]=-0.1 is outside [0, 1]",
       [](GltfScene& s) { s.nodes[0].material.rgba[0] = -0.1f; }},
      {"material.rgba[1]=nan", [&](GltfScene& s) { s.nodes[0].material.rgba[1] = nan; }},
      {"nodes[1] 'other': has 1 instance_translations but no positions",
       [](GltfScene& s) {
         s.nodes[1].instance_translations = {{0, 0, 0}};
       }},
      {"nodes[1]: name is not valid UTF-8", [](GltfScene& s) { s.nodes[1].name = "\xC3("; }},
      {"scene: root_name is not valid UTF-8", [](GltfScene& s) { s.root_name = "\xED\xA0\x80"; }},
      {"extras has a \"layer\" key",
       [](GltfScene& s) {
         s.nodes[0].layer = "a";
         s.nodes[0].extras["layer"] = "b";
       }},
  };
  for (const Case& c : cases) {
    GltfScene s = valid_scene();
    c.breaks(s);
    SCOPED_TRACE(c.expected);
    EXPECT_THROW_WITH(encode_glb(s), std::invalid_argument, c.expected);
    EXPECT_THROW_WITH(encode_glb(s), std::invalid_argument, "[wsm::io::encode_glb] ");
  }
}

TEST(GltfWrite, UnwritablePathThrowsFileError) {
  const test::ScratchDir dir;
  const auto path = dir / "no-such-folder" / "scene.glb";
  EXPECT_THROW_WITH(write_glb(path, valid_scene()), FileError, "no-such-folder");
  EXPECT_FALSE(std::filesystem::exists(path));
  // Bad input is reported as such, before any file is touched.
  GltfScene bad = valid_scene();
  bad.nodes[0].indices[0] = 99;
  EXPECT_THROW(write_glb(dir / "bad.glb", bad), std::invalid_argument);
  EXPECT_FALSE(std::filesystem::exists(dir / "bad.glb"));
}

TEST(GltfWrite, EmptySceneIsTheRootOnly) {
  const test::ScratchDir dir;
  write_glb(dir / "empty.glb", GltfScene{});
  const std::string bytes = read_file(dir / "empty.glb");
  Glb g;
  ASSERT_NO_THROW(g = parse_glb(bytes));
  // Header (12) and the JSON chunk (8 + padded text), no BIN chunk.
  EXPECT_EQ(bytes.size(), 20u + u32_at(bytes, 12));
  EXPECT_TRUE(g.bin.empty());
  ASSERT_EQ(g.doc.at("nodes").size(), 1u);
  EXPECT_EQ(g.doc.at("nodes").at(0).at("name"), "wsm_world");
  EXPECT_FALSE(g.doc.at("nodes").at(0).contains("children"));  // glTF forbids empty arrays
  for (const char* key :
       {"meshes", "accessors", "bufferViews", "buffers", "materials", "extensionsUsed"}) {
    EXPECT_FALSE(g.doc.contains(key)) << key;
  }
  EXPECT_EQ(g.doc.at("asset").at("version"), "2.0");
}

// --- 3. The z-up root -------------------------------------------------------------------------

Eigen::Matrix4d matrix_of(const json& node) {
  const json& m = node.at("matrix");
  Eigen::Matrix4d T;
  for (int c = 0; c < 4; ++c) {
    for (int r = 0; r < 4; ++r) T(r, c) = m.at(static_cast<std::size_t>(4 * c + r)).get<double>();
  }
  return T;
}

TEST(GltfWrite, ZUpRootMapsZToGltfY) {
  const Glb g = parse_glb(encode_glb(GltfScene{}));
  const Eigen::Matrix4d T = matrix_of(g.doc.at("nodes").at(0));
  // A rotation: orthonormal with determinant +1, no translation.
  const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
  EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
  EXPECT_EQ(Eigen::Vector3d(T.topRightCorner<3, 1>()), Eigen::Vector3d::Zero());
  EXPECT_EQ(Eigen::RowVector4d(T.row(3)), Eigen::RowVector4d(0, 0, 0, 1));
  // Source up (z) becomes glTF up (y); x stays; source y points away from a glTF viewer (-z).
  EXPECT_LT((R * Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitY()).norm(), 1e-12);
  EXPECT_LT((R * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitX()).norm(), 1e-12);
  EXPECT_LT((R * Eigen::Vector3d::UnitY() + Eigen::Vector3d::UnitZ()).norm(), 1e-12);
  // The same as the angle-axis rotation of -90 deg about x.
  const Eigen::Matrix3d expected =
      Eigen::AngleAxisd(-std::acos(-1.0) / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  EXPECT_LT((R - expected).norm(), 1e-12);

  GltfScene y_up;
  y_up.z_up = false;
  y_up.root_name = "world";
  const Glb h = parse_glb(encode_glb(y_up));
  EXPECT_FALSE(h.doc.at("nodes").at(0).contains("matrix"));
  EXPECT_EQ(h.doc.at("nodes").at(0).at("name"), "world");
}

}  // namespace
}  // namespace wsm::io
