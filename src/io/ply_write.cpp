// SPDX-License-Identifier: BSD-3-Clause
#include <algorithm>
#include <bit>
#include <charconv>
#include <cstring>

#include "wsm/io/file_access.h"
#include "wsm/io/ply.h"

namespace wsm::io {

namespace {

// Appends values in one PLY encoding.
class BodyWriter {
 public:
  BodyWriter(std::string& out, PlyFormat format) : out_(out), format_(format) {}

  void f32(float v) { value(v); }
  void u8(std::uint8_t v) { value(v); }
  void i32(std::int32_t v) { value(v); }
  void end_line() {
    if (format_ == PlyFormat::ascii) {
      out_ += '\n';
      first_ = true;
    }
  }

 private:
  // One value: shortest round-trip text in ascii, raw bytes in the file's byte order otherwise.
  template <typename T>
  void value(T v) {
    if (format_ != PlyFormat::ascii) {
      raw(&v, sizeof v);
      return;
    }
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, +v);  // + prints uint8 as a number
    text(buf, r.ptr);
  }
  void text(const char* b, const char* e) {
    if (!first_) out_ += ' ';
    first_ = false;
    out_.append(b, e);
  }
  void raw(const void* p, std::size_t n) {
    unsigned char b[8];
    std::memcpy(b, p, n);
    if ((format_ == PlyFormat::binary_big_endian) == (std::endian::native == std::endian::little)) {
      std::reverse(b, b + n);
    }
    out_.append(reinterpret_cast<const char*>(b), n);
  }

  std::string& out_;
  PlyFormat format_;
  bool first_ = true;
};

struct VertexArrays {
  const std::vector<Eigen::Vector3f>& positions;
  const std::vector<Eigen::Vector3f>& normals;
  const std::vector<core::Rgb8>& colors;
  const std::vector<Eigen::Vector2f>& uvs;
  const std::vector<float>& intensities;
};

std::string encode(const VertexArrays& v, const std::vector<std::array<std::uint32_t, 3>>& tris,
                   PlyFormat format) {
  std::string out = "ply\nformat " + std::string(to_string(format)) + " 1.0\ncomment written by wsm\n";
  out += "element vertex " + std::to_string(v.positions.size()) +
         "\nproperty float x\nproperty float y\nproperty float z\n";
  if (!v.normals.empty()) out += "property float nx\nproperty float ny\nproperty float nz\n";
  if (!v.colors.empty()) out += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  if (!v.uvs.empty()) out += "property float texture_u\nproperty float texture_v\n";
  if (!v.intensities.empty()) out += "property float intensity\n";
  if (!tris.empty()) {
    out += "element face " + std::to_string(tris.size()) + "\nproperty list uchar int vertex_indices\n";
  }
  out += "end_header\n";
  BodyWriter w(out, format);
  for (std::size_t i = 0; i < v.positions.size(); ++i) {
    for (int k = 0; k < 3; ++k) w.f32(v.positions[i][k]);
    if (!v.normals.empty()) for (int k = 0; k < 3; ++k) w.f32(v.normals[i][k]);
    if (!v.colors.empty()) {
      w.u8(v.colors[i].r);
      w.u8(v.colors[i].g);
      w.u8(v.colors[i].b);
    }
    if (!v.uvs.empty()) for (int k = 0; k < 2; ++k) w.f32(v.uvs[i][k]);
    if (!v.intensities.empty()) w.f32(v.intensities[i]);
    w.end_line();
  }
  for (const auto& t : tris) {
    w.u8(3);
    for (std::uint32_t idx : t) w.i32(static_cast<std::int32_t>(idx));
    w.end_line();
  }
  return out;
}

}  // namespace

std::string encode_ply(const core::Mesh& mesh, const PlyWriteParams& params) {
  mesh.check_consistent("wsm::io::encode_ply");
  static const std::vector<float> kNone;
  return encode({mesh.vertices, mesh.normals, mesh.colors, mesh.uvs, kNone}, mesh.triangles,
                params.format);
}

std::string encode_ply(const core::Cloud& cloud, const PlyWriteParams& params) {
  cloud.check_consistent("wsm::io::encode_ply");
  static const std::vector<Eigen::Vector2f> kNoUv;
  return encode({cloud.positions, cloud.normals, cloud.colors, kNoUv, cloud.intensities}, {},
                params.format);
}

void write_ply(const std::filesystem::path& path, const core::Mesh& mesh,
               const PlyWriteParams& params) {
  write_file_atomic(path, encode_ply(mesh, params));
}

void write_ply(const std::filesystem::path& path, const core::Cloud& cloud,
               const PlyWriteParams& params) {
  write_file_atomic(path, encode_ply(cloud, params));
}

}  // namespace wsm::io
