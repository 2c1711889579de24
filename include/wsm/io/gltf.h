// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// A writer of binary glTF 2.0 (.glb) scenes: named nodes in a hierarchy, each with at most one
// mesh primitive, so that any glTF viewer (three.js, Blender, model-viewer) shows the workspace
// model without a wsm-specific reader. It knows nothing of planes, objects or octrees: higher
// modules translate their results into GltfNodes and tag them with a layer.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "wsm/io/export.h"

namespace wsm::io {

/// A node's surface: a glTF metallic-roughness material with metallic 0 and roughness 0.9 (a
/// matte look, and the fallback KHR_materials_unlit recommends), so shaded meshes do not render
/// as dark metal in viewers without an environment map. Identical materials are written once.
struct GltfMaterial {
  /// Linear base colour and opacity, each in [0, 1]. Alpha < 1 writes alphaMode BLEND.
  std::array<float, 4> rgba{0.8f, 0.8f, 0.8f, 1.0f};
  /// KHR_materials_unlit: drawn with the flat colour, ignoring lights; for points, lines and
  /// octree boxes, whose normals are absent or meaningless.
  bool unlit = false;
  /// Both faces drawn (open surfaces such as planes seen from below).
  bool double_sided = false;
  std::string name;
};

/// The glTF primitive mode: triangles (4), lines (1), line_strip (3), points (0).
enum class GltfPrimitive { triangles, lines, line_strip, points };

/// One glTF node, with a mesh of one primitive when it has positions, else a pure grouping node.
/// Positions, normals and instance translations are in the node's frame, in the source units
/// (metres for wsm).
struct GltfNode {
  /// e.g. "plane:table", "object:3:mug", "octree:occupied:10mm", "path:tcp"; also the mesh name.
  std::string name;
  /// Written as node extras {"layer": layer}, which the viewer toggles by; empty: no key.
  std::string layer;
  /// The node's pose in its parent's frame; written as the node "matrix" unless it is exactly
  /// identity. Must be finite and affine (last row 0 0 0 1), as glTF needs a TRS-decomposable
  /// matrix.
  Eigen::Matrix4d T_parent_node = Eigen::Matrix4d::Identity();
  GltfPrimitive primitive = GltfPrimitive::triangles;
  /// Vertex positions (POSITION, float VEC3, with min / max).
  std::vector<Eigen::Vector3f> positions;
  /// Empty or one per position (NORMAL). glTF expects unit length; lengths are written as they
  /// are, not checked (zero normals of unreferenced vertices are harmless to renderers).
  std::vector<Eigen::Vector3f> normals;
  /// Empty or one per position: COLOR_0 as normalized unsigned byte VEC4 with alpha 255 (VEC4,
  /// because glTF wants each vertex attribute element 4-byte aligned). glTF reads vertex colours
  /// as linear and multiplies them with the base colour; the bytes are written unchanged.
  std::vector<std::array<std::uint8_t, 3>> colors;
  /// Empty: non-indexed. Written as uint16 when every index is below 65535, else uint32 (glTF
  /// reserves the largest value of the component type, so 65535 itself needs uint32).
  std::vector<std::uint32_t> indices;
  GltfMaterial material{};
  /// GPU instancing (EXT_mesh_gpu_instancing, listed in extensionsUsed only, never required, so
  /// readers without it still load the file and draw the mesh once, untranslated): when
  /// non-empty, the mesh is drawn once per entry, translated in the node frame. Needs positions.
  std::vector<Eigen::Vector3f> instance_translations;
  /// Empty or one per translation: per-instance scale factors along x, y, z.
  std::vector<Eigen::Vector3f> instance_scales;
  /// More string extras besides "layer" (which must then not be a key here when layer is set).
  std::map<std::string, std::string> extras;
  /// Index of another node in GltfScene::nodes; -1: a child of the root.
  int parent = -1;
};

/// A whole scene: a root node holding the nodes whose parent is -1.
struct GltfScene {
  /// The root node's (and the glTF scene's) name.
  std::string root_name = "wsm_world";
  /// glTF is +y up. When z_up is true the source frame is +z up and the root carries the
  /// rotation of -90 deg about x, which maps source (0, 0, 1) to glTF (0, 1, 0) (and source
  /// +y to glTF -z); when false the root has no transform.
  bool z_up = true;
  /// In any order; parents need not come before their children.
  std::vector<GltfNode> nodes;
  /// Written both as asset extras (file metadata, shown by glTF tools) and as scene extras
  /// (which three.js exposes as the loaded scene's userData).
  std::map<std::string, std::string> extras;
};

/// The .glb bytes of `scene`: a 12-byte header ("glTF", version 2), the JSON chunk (padded with
/// spaces) and, when there is any vertex data, one BIN chunk (padded with zeros; every buffer
/// view starts 4-byte aligned). asset.generator is "wsm". An empty scene gives a file with the
/// root node only. Throws std::invalid_argument naming the node (index and name) and field on:
/// non-finite positions, normals, instance translations or scales; normals, colours or instance
/// scales whose count is neither 0 nor the positions' (translations') count; instances without
/// positions; an index out of range; a triangle (lines) index count, or vertex count when
/// non-indexed, not a multiple of 3 (2); a parent out of range or a cycle of parents; a
/// non-finite or non-affine matrix; rgba outside [0, 1]; strings that are not UTF-8; a "layer"
/// key in extras beside a non-empty layer; a file above the 4 GiB GLB limit. Thread-safe: no
/// shared state. Cost is linear in the data; large arrays (e.g. 500k instances) are copied into
/// the BIN chunk, never through JSON.
[[nodiscard]] WSM_IO_EXPORT std::string encode_glb(const GltfScene& scene);

/// Writes encode_glb(scene) to `path` atomically (see write_file_atomic). Throws
/// std::invalid_argument as encode_glb, FileError naming `path` when it cannot be written.
WSM_IO_EXPORT void write_glb(const std::filesystem::path& path, const GltfScene& scene);

}  // namespace wsm::io
