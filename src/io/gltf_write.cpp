// SPDX-License-Identifier: BSD-3-Clause
// Binary glTF 2.0 writer. Layout after the glTF 2.0 specification (Khronos), §3.6 "Binary data
// storage", §3.7 "Geometry" and §4.4 "GLB file format specification"; the instancing and unlit
// node / material fields after the EXT_mesh_gpu_instancing and KHR_materials_unlit extension
// specifications.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>
#include <string_view>
#include <tuple>

#include "wsm/core/format.h"
#include "wsm/io/file_access.h"
#include "wsm/io/gltf.h"

namespace wsm::io {

namespace {

using nlohmann::json;

constexpr std::string_view kWhere = "wsm::io::encode_glb";

// glTF enumerations (spec §5.24 bufferView.target, §5.1 accessor.componentType, §5.24 mode).
constexpr int kArrayBuffer = 34962;         // vertex attributes
constexpr int kElementArrayBuffer = 34963;  // vertex indices
constexpr int kUnsignedByte = 5121;
constexpr int kUnsignedShort = 5123;
constexpr int kUnsignedInt = 5125;
constexpr int kFloat = 5126;

constexpr const char* kUnlit = "KHR_materials_unlit";
constexpr const char* kInstancing = "EXT_mesh_gpu_instancing";

template <typename... Parts>
[[noreturn]] void fail(const Parts&... parts) {
  throw std::invalid_argument(core::format_message(kWhere, parts...));
}

std::string label(std::size_t i, const GltfNode& n) {
  return "nodes[" + std::to_string(i) + "] '" + n.name + "'";
}

std::size_t pad4(std::size_t n) { return (n + 3) & ~std::size_t{3}; }

// Strict UTF-8 (no overlong forms, surrogates or code points past U+10FFFF): JSON text must be
// UTF-8, and nlohmann::json would otherwise throw a message naming no field.
bool is_utf8(std::string_view s) {
  static constexpr std::uint32_t kMinCodePoint[] = {0, 0, 0x80, 0x800, 0x10000};
  std::size_t i = 0;
  while (i < s.size()) {
    const auto c = static_cast<unsigned char>(s[i]);
    std::size_t len = 0;
    std::uint32_t cp = 0;
    if (c < 0x80) {
      ++i;
      continue;
    }
    if ((c >> 5) == 0x6) {
      len = 2;
      cp = c & 0x1Fu;
    } else if ((c >> 4) == 0xE) {
      len = 3;
      cp = c & 0x0Fu;
    } else if ((c >> 3) == 0x1E) {
      len = 4;
      cp = c & 0x07u;
    } else {
      return false;
    }
    if (s.size() - i < len) return false;
    for (std::size_t k = 1; k < len; ++k) {
      const auto cc = static_cast<unsigned char>(s[i + k]);
      if ((cc >> 6) != 0x2) return false;
      cp = (cp << 6) | (cc & 0x3Fu);
    }
    if (cp < kMinCodePoint[len] || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return false;
    i += len;
  }
  return true;
}

void check_utf8(std::string_view s, const std::string& owner, const std::string& field) {
  if (!is_utf8(s)) fail(owner, ": ", field, " is not valid UTF-8");
}

void check_extras(const std::map<std::string, std::string>& extras, const std::string& owner) {
  for (const auto& [key, value] : extras) {
    check_utf8(key, owner, "an extras key");
    check_utf8(value, owner, "extras[\"" + key + "\"]");
  }
}

void check_finite(const std::vector<Eigen::Vector3f>& v, const std::string& owner,
                  const char* field) {
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!v[i].allFinite()) {
      fail(owner, ": ", field, "[", i, "]=(", v[i].x(), ", ", v[i].y(), ", ", v[i].z(),
           ") is not finite");
    }
  }
}

void check_count(std::size_t count, std::size_t expected, const std::string& owner,
                 const char* field, const char* per) {
  if (count != 0 && count != expected) {
    fail(owner, ": ", field, " has ", count, " entries, must be 0 or one per ", per, " (", expected,
         ")");
  }
}

// Everything encode_glb's header promises to reject for one node, before anything is written.
void check_node(std::size_t i, const GltfNode& n, std::size_t node_count) {
  const std::string who = label(i, n);
  check_utf8(n.name, "nodes[" + std::to_string(i) + "]", "name");
  check_utf8(n.layer, who, "layer");
  check_utf8(n.material.name, who, "material.name");
  check_extras(n.extras, who);
  if (!n.layer.empty() && n.extras.count("layer") != 0) {
    fail(who, ": extras has a \"layer\" key and layer='", n.layer, "' is set too; use one");
  }
  if (n.parent < -1 || n.parent >= static_cast<long long>(node_count)) {
    fail(who, ": parent=", n.parent, " is out of range (-1 or 0 .. ", node_count, " - 1)");
  }
  if (n.parent == static_cast<long long>(i))
    fail(who, ": parent=", n.parent, " is the node itself");
  if (!n.T_parent_node.allFinite()) fail(who, ": T_parent_node is not finite");
  const double last_row_error =
      (n.T_parent_node.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff();
  if (last_row_error > 1e-9) {
    fail(who, ": T_parent_node's last row is not 0 0 0 1 (glTF needs an affine matrix)");
  }
  for (std::size_t k = 0; k < 4; ++k) {
    const float c = n.material.rgba[k];
    if (!(c >= 0.0f && c <= 1.0f)) fail(who, ": material.rgba[", k, "]=", c, " is outside [0, 1]");
  }
  const std::size_t vertices = n.positions.size();
  check_finite(n.positions, who, "positions");
  check_finite(n.normals, who, "normals");
  check_count(n.normals.size(), vertices, who, "normals", "position");
  check_count(n.colors.size(), vertices, who, "colors", "position");
  for (std::size_t k = 0; k < n.indices.size(); ++k) {
    if (n.indices[k] >= vertices) {
      fail(who, ": indices[", k, "]=", n.indices[k], " is out of range (", vertices, " positions)");
    }
  }
  const std::size_t elements = n.indices.empty() ? vertices : n.indices.size();
  const char* counted = n.indices.empty() ? "vertex count (non-indexed)" : "index count";
  switch (n.primitive) {
    case GltfPrimitive::triangles:
      if (elements % 3 != 0)
        fail(who, ": triangles ", counted, " ", elements, " is not a multiple of 3");
      break;
    case GltfPrimitive::lines:
      if (elements % 2 != 0)
        fail(who, ": lines ", counted, " ", elements, " is not a multiple of 2");
      break;
    case GltfPrimitive::line_strip:
    case GltfPrimitive::points:
      break;
    default:
      fail(who, ": primitive=", static_cast<int>(n.primitive), " is not a GltfPrimitive");
  }
  check_finite(n.instance_translations, who, "instance_translations");
  check_finite(n.instance_scales, who, "instance_scales");
  check_count(n.instance_scales.size(), n.instance_translations.size(), who, "instance_scales",
              "instance translation");
  if (!n.instance_translations.empty() && vertices == 0) {
    fail(who, ": has ", n.instance_translations.size(),
         " instance_translations but no positions (instancing needs a mesh)");
  }
}

// Parents must form a forest: follows each node's parent chain once (memoized), O(nodes).
void check_no_cycle(const std::vector<GltfNode>& nodes) {
  enum : std::uint8_t { kUnseen, kOnPath, kDone };
  std::vector<std::uint8_t> state(nodes.size(), kUnseen);
  std::vector<std::size_t> path;
  for (std::size_t start = 0; start < nodes.size(); ++start) {
    path.clear();
    std::size_t i = start;
    for (;;) {
      if (state[i] == kDone) break;
      if (state[i] == kOnPath) {
        fail(label(i, nodes[i]), ": parent=", nodes[i].parent, " closes a cycle of parents");
      }
      state[i] = kOnPath;
      path.push_back(i);
      if (nodes[i].parent < 0) break;
      i = static_cast<std::size_t>(nodes[i].parent);
    }
    for (std::size_t k : path) state[k] = kDone;
  }
}

// Writes `v` at `dst` in little-endian byte order (glTF binary data is little-endian).
template <typename T>
char* put_le(char* dst, T v) {
  std::memcpy(dst, &v, sizeof v);
  if constexpr (std::endian::native == std::endian::big) std::reverse(dst, dst + sizeof v);
  return dst + sizeof v;
}

// The BIN chunk and its buffer views, one view per accessor (so no byteStride is needed).
class BinBuilder {
 public:
  // Appends a view of `bytes` bytes at a 4-aligned offset, fills it by `fill(char*)` and pads it
  // with zeros to a multiple of 4 (so the next view is aligned too); returns the view index.
  template <typename Fill>
  int add_view(std::size_t bytes, int target, Fill&& fill) {
    const std::size_t offset = data_.size();
    data_.resize(offset + pad4(bytes), '\0');
    fill(data_.data() + offset);
    json view = {{"buffer", 0}, {"byteOffset", offset}, {"byteLength", bytes}};
    if (target != 0) view["target"] = target;
    views_.push_back(std::move(view));
    return static_cast<int>(views_.size() - 1);
  }

  [[nodiscard]] const std::string& data() const { return data_; }
  [[nodiscard]] json& views() { return views_; }

 private:
  std::string data_;
  json views_ = json::array();
};

class DocumentBuilder {
 public:
  int vec3_accessor(const std::vector<Eigen::Vector3f>& v, int target, bool with_bounds) {
    const int view = bin_.add_view(v.size() * 12, target, [&](char* p) {
      for (const Eigen::Vector3f& x : v) {
        p = put_le(p, x.x());
        p = put_le(p, x.y());
        p = put_le(p, x.z());
      }
    });
    json acc = {
        {"bufferView", view}, {"componentType", kFloat}, {"count", v.size()}, {"type", "VEC3"}};
    if (with_bounds) {
      // Spec §3.7.2.1: POSITION needs min and max. float -> double is exact, and the JSON
      // number prints back to the same float.
      Eigen::Vector3f lo = v.front(), hi = v.front();
      for (const Eigen::Vector3f& x : v) {
        lo = lo.cwiseMin(x);
        hi = hi.cwiseMax(x);
      }
      acc["min"] = json::array({double{lo.x()}, double{lo.y()}, double{lo.z()}});
      acc["max"] = json::array({double{hi.x()}, double{hi.y()}, double{hi.z()}});
    }
    return add_accessor(std::move(acc));
  }

  int color_accessor(const std::vector<std::array<std::uint8_t, 3>>& colors) {
    const int view = bin_.add_view(colors.size() * 4, kArrayBuffer, [&](char* p) {
      for (const auto& c : colors) {
        std::memcpy(p, c.data(), 3);
        p[3] = static_cast<char>(0xFF);
        p += 4;
      }
    });
    return add_accessor({{"bufferView", view},
                         {"componentType", kUnsignedByte},
                         {"normalized", true},
                         {"count", colors.size()},
                         {"type", "VEC4"}});
  }

  int index_accessor(const std::vector<std::uint32_t>& indices) {
    // Spec §3.7.2.1: an index accessor must not hold its component type's largest value.
    const std::uint32_t top = *std::max_element(indices.begin(), indices.end());
    const bool narrow = top < std::numeric_limits<std::uint16_t>::max();
    const std::size_t size = narrow ? 2 : 4;
    const int view = bin_.add_view(indices.size() * size, kElementArrayBuffer, [&](char* p) {
      for (std::uint32_t i : indices) {
        p = narrow ? put_le(p, static_cast<std::uint16_t>(i)) : put_le(p, i);
      }
    });
    return add_accessor({{"bufferView", view},
                         {"componentType", narrow ? kUnsignedShort : kUnsignedInt},
                         {"count", indices.size()},
                         {"type", "SCALAR"}});
  }

  int material(const GltfMaterial& m) {
    auto key = std::make_tuple(m.rgba, m.unlit, m.double_sided, m.name);
    if (const auto it = material_index_.find(key); it != material_index_.end()) return it->second;
    json pbr = {{"baseColorFactor", json::array({double{m.rgba[0]}, double{m.rgba[1]},
                                                 double{m.rgba[2]}, double{m.rgba[3]}})},
                {"metallicFactor", 0.0},
                {"roughnessFactor", 0.9}};
    json jm = {{"pbrMetallicRoughness", std::move(pbr)}};
    if (!m.name.empty()) jm["name"] = m.name;
    if (m.rgba[3] < 1.0f) jm["alphaMode"] = "BLEND";
    if (m.double_sided) jm["doubleSided"] = true;
    if (m.unlit) {
      jm["extensions"][kUnlit] = json::object();
      extensions_used_.insert(kUnlit);
    }
    materials_.push_back(std::move(jm));
    const int index = static_cast<int>(materials_.size() - 1);
    material_index_.emplace(std::move(key), index);
    return index;
  }

  // The mesh of one node (which has positions); returns its index.
  int mesh(const GltfNode& n) {
    json attributes = {{"POSITION", vec3_accessor(n.positions, kArrayBuffer, true)}};
    if (!n.normals.empty()) attributes["NORMAL"] = vec3_accessor(n.normals, kArrayBuffer, false);
    if (!n.colors.empty()) attributes["COLOR_0"] = color_accessor(n.colors);
    json primitive = {{"attributes", std::move(attributes)},
                      {"mode", mode(n.primitive)},
                      {"material", material(n.material)}};
    if (!n.indices.empty()) primitive["indices"] = index_accessor(n.indices);
    json jm = {{"primitives", json::array({std::move(primitive)})}};
    if (!n.name.empty()) jm["name"] = n.name;
    meshes_.push_back(std::move(jm));
    return static_cast<int>(meshes_.size() - 1);
  }

  // The node's EXT_mesh_gpu_instancing object. Instance attributes are not vertex attributes,
  // so their views have no target.
  json instancing(const GltfNode& n) {
    json attributes = {{"TRANSLATION", vec3_accessor(n.instance_translations, 0, false)}};
    if (!n.instance_scales.empty()) {
      attributes["SCALE"] = vec3_accessor(n.instance_scales, 0, false);
    }
    extensions_used_.insert(kInstancing);
    return {{"attributes", std::move(attributes)}};
  }

  // The whole document: `nodes` already holds the root (index 0) and one entry per scene node.
  json finish(json nodes, const GltfScene& scene) {
    json doc;
    doc["asset"] = {{"version", "2.0"}, {"generator", "wsm"}};
    json scn = {{"nodes", json::array({0})}};
    if (!scene.root_name.empty()) scn["name"] = scene.root_name;
    if (!scene.extras.empty()) {
      json extras(scene.extras);
      doc["asset"]["extras"] = extras;
      scn["extras"] = std::move(extras);
    }
    doc["scene"] = 0;
    doc["scenes"] = json::array({std::move(scn)});
    doc["nodes"] = std::move(nodes);
    // Spec: top-level arrays, when present, must not be empty.
    if (!meshes_.empty()) doc["meshes"] = std::move(meshes_);
    if (!materials_.empty()) doc["materials"] = std::move(materials_);
    if (!accessors_.empty()) doc["accessors"] = std::move(accessors_);
    if (!bin_.views().empty()) doc["bufferViews"] = std::move(bin_.views());
    if (!bin_.data().empty()) {
      const json buffer = {{"byteLength", bin_.data().size()}};  // the GLB's BIN chunk
      doc["buffers"] = json::array({buffer});
    }
    // Used, never required: a reader without instancing still draws each mesh once.
    if (!extensions_used_.empty()) doc["extensionsUsed"] = extensions_used_;
    return doc;
  }

  [[nodiscard]] const std::string& bin() const { return bin_.data(); }

 private:
  static int mode(GltfPrimitive p) {
    switch (p) {
      case GltfPrimitive::points:
        return 0;
      case GltfPrimitive::lines:
        return 1;
      case GltfPrimitive::line_strip:
        return 3;
      case GltfPrimitive::triangles:
        break;
    }
    return 4;
  }

  int add_accessor(json acc) {
    accessors_.push_back(std::move(acc));
    return static_cast<int>(accessors_.size() - 1);
  }

  BinBuilder bin_;
  json accessors_ = json::array();
  json meshes_ = json::array();
  json materials_ = json::array();
  std::map<std::tuple<std::array<float, 4>, bool, bool, std::string>, int> material_index_;
  std::set<std::string> extensions_used_;
};

// glTF matrices are column-major (spec §5.25 node.matrix).
json column_major(const Eigen::Matrix4d& T) {
  json m = json::array();
  for (int c = 0; c < 4; ++c) {
    for (int r = 0; r < 3; ++r) m.push_back(T(r, c));
    m.push_back(c == 3 ? 1.0 : 0.0);  // the last row, checked to be 0 0 0 1 within 1e-9
  }
  return m;
}

void append_u32(std::string& out, std::uint32_t v) {
  char b[4];
  put_le(b, v);
  out.append(b, 4);
}

}  // namespace

std::string encode_glb(const GltfScene& scene) {
  check_utf8(scene.root_name, "scene", "root_name");
  check_extras(scene.extras, "scene");
  const std::vector<GltfNode>& nodes = scene.nodes;
  if (nodes.size() >= static_cast<std::size_t>(std::numeric_limits<int>::max())) {
    fail("scene has ", nodes.size(), " nodes, too many");
  }
  for (std::size_t i = 0; i < nodes.size(); ++i) check_node(i, nodes[i], nodes.size());
  check_no_cycle(nodes);

  // glTF node k + 1 is scene.nodes[k]; glTF node 0 is the root.
  std::vector<std::vector<int>> children(nodes.size() + 1);
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    children[static_cast<std::size_t>(nodes[i].parent + 1)].push_back(static_cast<int>(i + 1));
  }

  DocumentBuilder doc;
  json jnodes = json::array();
  json root = json::object();
  if (!scene.root_name.empty()) root["name"] = scene.root_name;
  if (scene.z_up) {
    // Rotation by -90 deg about x: columns are the images of x, y, z: (1,0,0), (0,0,-1), (0,1,0),
    // so source +z becomes glTF +y.
    root["matrix"] = json::array({1, 0, 0, 0, 0, 0, -1, 0, 0, 1, 0, 0, 0, 0, 0, 1});
  }
  if (!children[0].empty()) root["children"] = children[0];
  jnodes.push_back(std::move(root));
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const GltfNode& n = nodes[i];
    json jn = json::object();
    if (!n.name.empty()) jn["name"] = n.name;
    if (n.T_parent_node != Eigen::Matrix4d::Identity())
      jn["matrix"] = column_major(n.T_parent_node);
    if (!children[i + 1].empty()) jn["children"] = children[i + 1];
    if (!n.positions.empty()) jn["mesh"] = doc.mesh(n);
    if (!n.instance_translations.empty()) jn["extensions"][kInstancing] = doc.instancing(n);
    if (!n.layer.empty() || !n.extras.empty()) {
      json extras(n.extras);
      if (!n.layer.empty()) extras["layer"] = n.layer;
      jn["extras"] = std::move(extras);
    }
    jnodes.push_back(std::move(jn));
  }

  std::string text = doc.finish(std::move(jnodes), scene).dump();
  text.resize(pad4(text.size()), ' ');  // spec §4.4.3.1: the JSON chunk is padded with spaces
  const std::string& bin = doc.bin();   // every view is padded, so its size is a multiple of 4
  const std::size_t total = 12 + 8 + text.size() + (bin.empty() ? 0 : 8 + bin.size());
  if (total > std::numeric_limits<std::uint32_t>::max()) {
    fail("the scene needs ", total, " bytes, more than a GLB file can hold (4 GiB)");
  }
  std::string out;
  out.reserve(total);
  out += "glTF";
  append_u32(out, 2);
  append_u32(out, static_cast<std::uint32_t>(total));
  append_u32(out, static_cast<std::uint32_t>(text.size()));
  out += "JSON";
  out += text;
  if (!bin.empty()) {
    append_u32(out, static_cast<std::uint32_t>(bin.size()));
    out.append("BIN\0", 4);
    out += bin;
  }
  return out;
}

void write_glb(const std::filesystem::path& path, const GltfScene& scene) {
  write_file_atomic(path, encode_glb(scene));
}

}  // namespace wsm::io
