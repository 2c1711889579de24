// SPDX-License-Identifier: BSD-3-Clause
#include <lzf.h>

#include <array>
#include <charconv>
#include <sstream>
#include <cstring>
#include <stdexcept>

#include "wsm/core/format.h"
#include "wsm/io/file_access.h"
#include "wsm/io/file_error.h"
#include "wsm/io/pcd.h"

namespace wsm::io {

namespace {

// One written field: its name, PCD type and which cloud attribute it holds (4 bytes each).
enum class Attr { x, y, z, rgba, normal_x, normal_y, normal_z, intensity };
struct OutField {
  const char* name;
  char type;
  Attr attr;
};

std::uint32_t float_bits(float v) {
  std::uint32_t b;
  std::memcpy(&b, &v, 4);
  return b;
}

// The raw 4 bytes of field `a` of point `i`.
std::uint32_t element(const core::Cloud& c, Attr a, std::size_t i) {
  switch (a) {
    case Attr::x: return float_bits(c.positions[i].x());
    case Attr::y: return float_bits(c.positions[i].y());
    case Attr::z: return float_bits(c.positions[i].z());
    case Attr::rgba: {
      const core::Rgb8& rgb = c.colors[i];
      return 0xFF000000u | (std::uint32_t(rgb.r) << 16) | (std::uint32_t(rgb.g) << 8) | rgb.b;
    }
    case Attr::normal_x: return float_bits(c.normals[i].x());
    case Attr::normal_y: return float_bits(c.normals[i].y());
    case Attr::normal_z: return float_bits(c.normals[i].z());
    case Attr::intensity: return float_bits(c.intensities[i]);
  }
  return 0;
}

std::vector<OutField> out_fields(const core::Cloud& cloud) {
  std::vector<OutField> f{{"x", 'F', Attr::x}, {"y", 'F', Attr::y}, {"z", 'F', Attr::z}};
  if (cloud.has_colors()) f.push_back({"rgba", 'U', Attr::rgba});
  if (cloud.has_normals()) {
    f.push_back({"normal_x", 'F', Attr::normal_x});
    f.push_back({"normal_y", 'F', Attr::normal_y});
    f.push_back({"normal_z", 'F', Attr::normal_z});
  }
  if (cloud.has_intensities()) f.push_back({"intensity", 'F', Attr::intensity});
  return f;
}

std::string header(const core::Cloud& cloud, const std::vector<OutField>& fields,
                   PcdEncoding encoding) {
  std::string h = "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS";
  for (const auto& f : fields) h += std::string(" ") + f.name;
  h += "\nSIZE";
  for (std::size_t i = 0; i < fields.size(); ++i) h += " 4";
  h += "\nTYPE";
  for (const auto& f : fields) h += std::string(" ") + f.type;
  h += "\nCOUNT";
  for (std::size_t i = 0; i < fields.size(); ++i) h += " 1";
  const Eigen::Vector3d t = cloud.T_cloud_sensor.translation();
  const Eigen::Quaterniond q(cloud.T_cloud_sensor.linear());
  std::ostringstream o;
  o.precision(17);
  o << "\nWIDTH " << cloud.width << "\nHEIGHT " << cloud.height << "\nVIEWPOINT " << t.x() << ' '
    << t.y() << ' ' << t.z() << ' ' << q.w() << ' ' << q.x() << ' ' << q.y() << ' ' << q.z()
    << "\nPOINTS " << cloud.size() << "\nDATA " << to_string(encoding) << '\n';
  return h + o.str();
}

void append_ascii(std::string& out, std::uint32_t bits, char type) {
  char buf[32];
  std::to_chars_result r{};
  if (type == 'F') {
    float v;
    std::memcpy(&v, &bits, 4);
    r = std::to_chars(buf, buf + sizeof buf, v);  // shortest text that reads back exactly
  } else {
    r = std::to_chars(buf, buf + sizeof buf, bits);
  }
  out.append(buf, r.ptr);
}

}  // namespace

std::string encode_pcd(const core::Cloud& cloud, const PcdWriteParams& params) {
  cloud.check_consistent("wsm::io::encode_pcd");
  const std::vector<OutField> fields = out_fields(cloud);
  const std::size_t n = cloud.size();
  std::string out = header(cloud, fields, params.encoding);
  switch (params.encoding) {
    case PcdEncoding::ascii: {
      out.reserve(out.size() + n * fields.size() * 10);
      for (std::size_t i = 0; i < n; ++i) {
        for (std::size_t k = 0; k < fields.size(); ++k) {
          if (k) out += ' ';
          append_ascii(out, element(cloud, fields[k].attr, i), fields[k].type);
        }
        out += '\n';
      }
      break;
    }
    case PcdEncoding::binary: {
      const std::size_t start = out.size();
      out.resize(start + n * fields.size() * 4);
      char* dst = out.data() + start;
      for (std::size_t i = 0; i < n; ++i) {
        for (const auto& f : fields) {
          const std::uint32_t bits = element(cloud, f.attr, i);
          std::memcpy(dst, &bits, 4);
          dst += 4;
        }
      }
      break;
    }
    case PcdEncoding::binary_compressed: {
      // Field-major layout (all x, then all y, ...), then LZF, as PCL writes it.
      std::vector<char> raw(n * fields.size() * 4);
      char* dst = raw.data();
      for (const auto& f : fields) {
        for (std::size_t i = 0; i < n; ++i, dst += 4) {
          const std::uint32_t bits = element(cloud, f.attr, i);
          std::memcpy(dst, &bits, 4);
        }
      }
      if (raw.size() > 0xFFFFFFFFu) {
        throw std::invalid_argument(core::format_message(
            "wsm::io::encode_pcd", "cloud of ", n, " points is too large for binary_compressed"));
      }
      std::vector<char> packed(raw.size() + raw.size() / 16 + 64);
      unsigned int packed_size = 0;
      if (!raw.empty()) {
        packed_size = lzf_compress(raw.data(), static_cast<unsigned>(raw.size()), packed.data(),
                                   static_cast<unsigned>(packed.size()));
        if (packed_size == 0) {
          throw std::runtime_error("[wsm::io::encode_pcd] LZF compression failed");
        }
      }
      const auto sizes = std::array<std::uint32_t, 2>{packed_size, static_cast<std::uint32_t>(raw.size())};
      out.append(reinterpret_cast<const char*>(sizes.data()), 8);
      out.append(packed.data(), packed_size);
      break;
    }
  }
  return out;
}

void write_pcd(const std::filesystem::path& path, const core::Cloud& cloud,
               const PcdWriteParams& params) {
  write_file_atomic(path, encode_pcd(cloud, params));
}

}  // namespace wsm::io
