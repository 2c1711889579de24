// SPDX-License-Identifier: BSD-3-Clause
// PCD decoding. The binary and binary_compressed layouts differ only in where element k of
// field f of point i lives:
//   binary:             data + i·point_size + f.offset + k·f.size         (point-major)
//   binary_compressed:  data + f.offset·N + i·(f.size·f.count) + k·f.size (field-major)
// so both are read by one strided column extractor; ascii is parsed into the binary layout.
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>

#include "io/lzf_decode.h"
#include "io/scratch.h"
#include "io/text_scan.h"
#include "wsm/io/file_access.h"
#include "wsm/io/file_error.h"
#include "wsm/io/pcd.h"

namespace wsm::io {

namespace {

// A strided view of one element of one field across all points.
struct Column {
  const unsigned char* base = nullptr;
  std::size_t stride = 0;
  char type = 'F';
  std::size_t size = 4;
};

template <typename T>
T load(const unsigned char* p) {
  T v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

float element_as_float(const Column& c, std::size_t i) {
  const unsigned char* p = c.base + i * c.stride;
  switch (c.type) {
    case 'F': return c.size == 4 ? load<float>(p) : static_cast<float>(load<double>(p));
    case 'U':
      switch (c.size) {
        case 1: return load<std::uint8_t>(p);
        case 2: return load<std::uint16_t>(p);
        case 4: return static_cast<float>(load<std::uint32_t>(p));
        default: return static_cast<float>(load<std::uint64_t>(p));
      }
    default:
      switch (c.size) {
        case 1: return load<std::int8_t>(p);
        case 2: return load<std::int16_t>(p);
        case 4: return static_cast<float>(load<std::int32_t>(p));
        default: return static_cast<float>(load<std::int64_t>(p));
      }
  }
}

void extract_floats(const Column& c, std::size_t n, float* out, std::size_t out_stride) {
  if (c.type == 'F' && c.size == 4) {  // the common case: a plain float column
    for (std::size_t i = 0; i < n; ++i) std::memcpy(out + i * out_stride, c.base + i * c.stride, 4);
    return;
  }
  for (std::size_t i = 0; i < n; ++i) out[i * out_stride] = element_as_float(c, i);
}

// Packed colour: PCL stores 0x00RRGGBB (or 0xAARRGGBB) in a uint32 or reinterpreted as a float.
void extract_colors(const Column& c, std::size_t n, std::vector<core::Rgb8>& out) {
  out.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const unsigned char* p = c.base + i * c.stride;
    std::uint32_t v = 0;
    if (c.size == 4) {
      v = load<std::uint32_t>(p);
    } else if (c.size == 8 && c.type == 'F') {  // a double holding the packed float value
      const auto f = static_cast<float>(load<double>(p));
      std::memcpy(&v, &f, 4);
    } else {
      v = static_cast<std::uint32_t>(element_as_float(c, i));
    }
    out[i] = core::Rgb8{static_cast<std::uint8_t>((v >> 16) & 0xFF),
                        static_cast<std::uint8_t>((v >> 8) & 0xFF),
                        static_cast<std::uint8_t>(v & 0xFF)};
  }
}

// Parses the ascii DATA section into the binary (point-major) layout.
void ascii_to_binary(std::string_view data, const PcdHeader& h, const std::string& source,
                     std::vector<unsigned char>& out) {
  // Each point needs at least 2 characters per element ("0 "): reject impossible counts before
  // allocating.
  std::size_t elements_per_point = 0;
  for (const auto& f : h.fields) elements_per_point += f.count;
  if (h.points > 0 && (data.size() + 1) / 2 / h.points < elements_per_point) {
    throw FileError(source, "ascii DATA is too short for POINTS " + std::to_string(h.points) +
                                " with " + std::to_string(elements_per_point) + " values each");
  }
  out.resize(h.points * h.point_size);
  std::size_t pos = 0;
  for (std::size_t i = 0; i < h.points; ++i) {
    unsigned char* point = out.data() + i * h.point_size;
    for (const auto& f : h.fields) {
      for (std::size_t k = 0; k < f.count; ++k) {
        const std::string_view tok = next_token(data, pos);
        if (tok.empty()) {
          throw FileError(source, "ascii DATA ends at point " + std::to_string(i) + " of " +
                                      std::to_string(h.points));
        }
        unsigned char* dst = point + f.offset + k * f.size;
        bool ok = true;
        if (f.type == 'F') {
          double v = 0;
          ok = parse_double(tok, v);
          if (f.size == 4) {
            const auto fv = static_cast<float>(v);
            std::memcpy(dst, &fv, 4);
          } else {
            std::memcpy(dst, &v, 8);
          }
        } else if (f.type == 'U') {
          std::uint64_t v = 0;
          ok = parse_uint(tok, v);
          std::memcpy(dst, &v, f.size);  // little-endian: the low bytes come first
        } else {
          std::int64_t v = 0;
          ok = parse_int(tok, v);
          std::memcpy(dst, &v, f.size);
        }
        if (!ok) {
          throw FileError(source, "ascii DATA value '" + std::string(tok.substr(0, 40)) +
                                      "' of field " + f.name + " at point " + std::to_string(i) +
                                      " is not a " + (f.type == 'F' ? "number" : "whole number"));
        }
      }
    }
  }
  if (!next_token(data, pos).empty()) {
    throw FileError(source, "ascii DATA has more values than POINTS " + std::to_string(h.points));
  }
}

}  // namespace

core::Cloud parse_pcd(std::string_view content, const std::string& source) {
  static_assert(std::endian::native == std::endian::little, "PCD decoding assumes little-endian");
  const PcdHeader h = parse_pcd_header(content, source);
  const std::string_view data = content.substr(h.data_offset);
  const std::size_t n = h.points;
  if (n != 0 && h.point_size > std::numeric_limits<std::uint64_t>::max() / n) {
    throw FileError(source, "POINTS " + std::to_string(n) + " times the point size overflows");
  }
  const std::uint64_t needed = static_cast<std::uint64_t>(n) * h.point_size;

  // Decoded bytes for ascii and compressed data, in a per-thread buffer (see scratch.h).
  thread_local std::vector<unsigned char> pool;
  ScratchBytes scratch(pool);
  std::vector<unsigned char>& owned = scratch.get();
  const unsigned char* bytes = nullptr;
  bool field_major = false;
  switch (h.encoding) {
    case PcdEncoding::ascii:
      ascii_to_binary(data, h, source, owned);
      bytes = owned.data();
      break;
    case PcdEncoding::binary:
      if (data.size() < needed) {
        throw FileError(source, "binary DATA is truncated: POINTS " + std::to_string(n) +
                                    " need " + std::to_string(needed) + " bytes, the file has " +
                                    std::to_string(data.size()));
      }
      bytes = reinterpret_cast<const unsigned char*>(data.data());
      break;
    case PcdEncoding::binary_compressed: {
      if (data.size() < 8) throw FileError(source, "binary_compressed DATA has no size words");
      std::uint32_t packed = 0, unpacked = 0;
      std::memcpy(&packed, data.data(), 4);
      std::memcpy(&unpacked, data.data() + 4, 4);
      if (packed > data.size() - 8) {
        throw FileError(source, "binary_compressed DATA is truncated: " + std::to_string(packed) +
                                    " compressed bytes announced, " +
                                    std::to_string(data.size() - 8) + " present");
      }
      if (unpacked != needed) {
        throw FileError(source, "binary_compressed DATA unpacks to " + std::to_string(unpacked) +
                                    " bytes but POINTS*point size is " + std::to_string(needed));
      }
      // LZF expands at most ~88x (a 3-byte back-reference copies 264 bytes); a larger claim is
      // corrupt, and checking it first keeps the allocation bounded by the file's own size.
      if (unpacked > 100ULL * packed + 1024) {
        throw FileError(source, "binary_compressed DATA claims " + std::to_string(unpacked) +
                                    " bytes from " + std::to_string(packed) +
                                    ", more than LZF can expand");
      }
      owned.resize(unpacked);
      if (unpacked > 0) {
        const std::size_t got =
            lzf_decode(reinterpret_cast<const std::uint8_t*>(data.data()) + 8, packed, owned.data(), unpacked);
        if (got != unpacked) {
          throw FileError(source, "binary_compressed DATA is corrupt (LZF decoded " +
                                      std::to_string(got) + " of " + std::to_string(unpacked) +
                                      " bytes)");
        }
      }
      bytes = owned.data();
      field_major = true;
      break;
    }
  }

  auto column = [&](const PcdField& f, std::size_t k) {
    Column c;
    c.type = f.type;
    c.size = f.size;
    if (field_major) {
      c.base = bytes + f.offset * n + k * f.size;
      c.stride = f.size * f.count;
    } else {
      c.base = bytes + f.offset + k * f.size;
      c.stride = h.point_size;
    }
    return c;
  };
  auto find = [&](std::string_view name) -> const PcdField* {
    for (const auto& f : h.fields) {
      if (f.name == name) return &f;
    }
    return nullptr;
  };

  const PcdField* fx = find("x");
  const PcdField* fy = find("y");
  const PcdField* fz = find("z");
  if (!fx || !fy || !fz) throw FileError(source, "has no x y z fields");

  core::Cloud cloud;
  cloud.width = h.width;
  cloud.height = h.height;
  cloud.positions.resize(n);
  float* pos = cloud.positions.empty() ? nullptr : cloud.positions[0].data();
  if (n > 0) {
    extract_floats(column(*fx, 0), n, pos + 0, 3);
    extract_floats(column(*fy, 0), n, pos + 1, 3);
    extract_floats(column(*fz, 0), n, pos + 2, 3);
  }
  const PcdField* frgb = find("rgb");
  if (!frgb) frgb = find("rgba");
  if (frgb && n > 0) extract_colors(column(*frgb, 0), n, cloud.colors);
  const PcdField* nx = find("normal_x");
  const PcdField* ny = find("normal_y");
  const PcdField* nz = find("normal_z");
  if (nx && ny && nz && n > 0) {
    cloud.normals.resize(n);
    float* nrm = cloud.normals[0].data();
    extract_floats(column(*nx, 0), n, nrm + 0, 3);
    extract_floats(column(*ny, 0), n, nrm + 1, 3);
    extract_floats(column(*nz, 0), n, nrm + 2, 3);
  }
  if (const PcdField* fi = find("intensity"); fi && n > 0) {
    cloud.intensities.resize(n);
    extract_floats(column(*fi, 0), n, cloud.intensities.data(), 1);
  }
  const double* vp = h.viewpoint;
  const Eigen::Quaterniond q(vp[3], vp[4], vp[5], vp[6]);
  if (q.norm() > 1e-9) {
    cloud.T_cloud_sensor.linear() = q.normalized().toRotationMatrix();
  }
  cloud.T_cloud_sensor.translation() = Eigen::Vector3d(vp[0], vp[1], vp[2]);
  return cloud;
}

core::Cloud read_pcd(const std::filesystem::path& path) {
  return with_file_bytes(path, [&](std::string_view bytes) { return parse_pcd(bytes, path.string()); });
}

}  // namespace wsm::io
