// SPDX-License-Identifier: BSD-3-Clause
// PLY decoding. Every element count and list length is checked against the bytes that remain
// before anything is allocated, so that a hostile header cannot request a huge buffer.
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>

#include "io/scratch.h"
#include "io/text_scan.h"
#include "wsm/io/file_access.h"
#include "wsm/io/file_error.h"
#include "wsm/io/ply.h"

namespace wsm::io {

std::string_view to_string(PlyFormat format) {
  switch (format) {
    case PlyFormat::ascii: return "ascii";
    case PlyFormat::binary_little_endian: return "binary_little_endian";
    case PlyFormat::binary_big_endian: return "binary_big_endian";
  }
  return "unknown";
}

namespace {

enum class Scalar { i8, u8, i16, u16, i32, u32, f32, f64 };

bool scalar_from_name(std::string_view s, Scalar& out) {
  static constexpr std::pair<std::string_view, Scalar> kNames[] = {
      {"char", Scalar::i8},     {"int8", Scalar::i8},     {"uchar", Scalar::u8},
      {"uint8", Scalar::u8},    {"short", Scalar::i16},   {"int16", Scalar::i16},
      {"ushort", Scalar::u16},  {"uint16", Scalar::u16},  {"int", Scalar::i32},
      {"int32", Scalar::i32},   {"uint", Scalar::u32},    {"uint32", Scalar::u32},
      {"float", Scalar::f32},   {"float32", Scalar::f32}, {"double", Scalar::f64},
      {"float64", Scalar::f64}};
  for (const auto& [name, type] : kNames) {
    if (s == name) {
      out = type;
      return true;
    }
  }
  return false;
}

std::size_t scalar_size(Scalar s) {
  switch (s) {
    case Scalar::i8: case Scalar::u8: return 1;
    case Scalar::i16: case Scalar::u16: return 2;
    case Scalar::i32: case Scalar::u32: case Scalar::f32: return 4;
    case Scalar::f64: return 8;
  }
  return 1;
}

struct Property {
  std::string name;
  Scalar type = Scalar::f32;
  bool is_list = false;
  Scalar count_type = Scalar::u8;
};

struct Element {
  std::string name;
  std::size_t count = 0;
  std::vector<Property> properties;
};

struct Header {
  PlyFormat format = PlyFormat::ascii;
  std::vector<Element> elements;
  std::size_t body_offset = 0;
};

[[noreturn]] void fail(const std::string& source, const std::string& problem) {
  throw FileError(source, problem);
}

Header parse_header(std::string_view content, const std::string& source) {
  Header h;
  if (content.substr(0, 3) != "ply") fail(source, "does not start with 'ply': not a PLY file");
  std::size_t pos = 0;
  bool have_format = false;
  bool done = false;
  int line_no = 0;
  while (pos < content.size() && !done) {
    std::size_t eol = content.find('\n', pos);
    if (eol == std::string_view::npos) fail(source, "header has no end_header line");
    const std::string_view line = trim(content.substr(pos, eol - pos));
    pos = eol + 1;
    ++line_no;
    const auto tok = split_ws(line, 8);
    if (line_no == 1) {
      if (line != "ply") fail(source, "first line is not 'ply'");
      continue;
    }
    if (tok.empty() || tok[0] == "comment" || tok[0] == "obj_info") continue;
    if (tok[0] == "format") {
      if (tok.size() < 2) fail(source, "format line has no format");
      if (tok[1] == "ascii") h.format = PlyFormat::ascii;
      else if (tok[1] == "binary_little_endian") h.format = PlyFormat::binary_little_endian;
      else if (tok[1] == "binary_big_endian") h.format = PlyFormat::binary_big_endian;
      else fail(source, "unknown format '" + std::string(tok[1]) + "'");
      have_format = true;
    } else if (tok[0] == "element") {
      std::uint64_t count = 0;
      if (tok.size() != 3 || !parse_uint(tok[2], count) || count > (1ULL << 40)) {
        fail(source, "element line '" + std::string(line.substr(0, 60)) + "' needs a name and a count");
      }
      h.elements.push_back({std::string(tok[1]), static_cast<std::size_t>(count), {}});
    } else if (tok[0] == "property") {
      if (h.elements.empty()) fail(source, "property before any element");
      if (h.elements.back().properties.size() >= 1024) fail(source, "more than 1024 properties");
      Property p;
      if (tok.size() == 5 && tok[1] == "list") {
        p.is_list = true;
        if (!scalar_from_name(tok[2], p.count_type) || !scalar_from_name(tok[3], p.type)) {
          fail(source, "unknown type in '" + std::string(line.substr(0, 60)) + "'");
        }
        if (p.count_type == Scalar::f32 || p.count_type == Scalar::f64) {
          fail(source, "list count type must be an integer in '" + std::string(line.substr(0, 60)) + "'");
        }
        p.name = std::string(tok[4]);
      } else if (tok.size() == 3) {
        if (!scalar_from_name(tok[1], p.type)) {
          fail(source, "unknown property type '" + std::string(tok[1]) + "'");
        }
        p.name = std::string(tok[2]);
      } else {
        fail(source, "malformed property line '" + std::string(line.substr(0, 60)) + "'");
      }
      h.elements.back().properties.push_back(p);
    } else if (tok[0] == "end_header") {
      done = true;
    } else {
      fail(source, "unknown header line '" + std::string(line.substr(0, 60)) + "'");
    }
  }
  if (!done) fail(source, "header has no end_header line");
  if (!have_format) fail(source, "header has no format line");
  h.body_offset = pos;
  return h;
}

// Reads scalars from the body in one of the three encodings.
class BodyReader {
 public:
  BodyReader(std::string_view body, PlyFormat format, const std::string& source)
      : body_(body), format_(format), source_(source) {}

  double read(Scalar type) {
    if (format_ == PlyFormat::ascii) return read_ascii(type);
    const std::size_t n = scalar_size(type);
    if (pos_ + n > body_.size()) fail(source_, "data is truncated (binary body ends early)");
    unsigned char b[8];
    std::memcpy(b, body_.data() + pos_, n);
    pos_ += n;
    const bool swap = (format_ == PlyFormat::binary_big_endian) ==
                      (std::endian::native == std::endian::little);
    if (swap) std::reverse(b, b + n);
    switch (type) {
      case Scalar::i8: return static_cast<std::int8_t>(b[0]);
      case Scalar::u8: return b[0];
      case Scalar::i16: return get<std::int16_t>(b);
      case Scalar::u16: return get<std::uint16_t>(b);
      case Scalar::i32: return get<std::int32_t>(b);
      case Scalar::u32: return get<std::uint32_t>(b);
      case Scalar::f32: return get<float>(b);
      case Scalar::f64: return get<double>(b);
    }
    return 0;
  }

  [[nodiscard]] std::size_t remaining() const { return body_.size() - pos_; }
  [[nodiscard]] bool at_end_of_data() {
    if (format_ != PlyFormat::ascii) return pos_ == body_.size();
    return next_token(body_, pos_).empty();
  }

 private:
  template <typename T>
  static double get(const unsigned char* b) {
    T v;
    std::memcpy(&v, b, sizeof v);
    return static_cast<double>(v);
  }

  double read_ascii(Scalar type) {
    const std::string_view tok = next_token(body_, pos_);
    if (tok.empty()) fail(source_, "data is truncated (ascii body ends early)");
    double v = 0;
    if (!parse_double(tok, v)) fail(source_, "value '" + std::string(tok.substr(0, 40)) + "' is not a number");
    if (type != Scalar::f32 && type != Scalar::f64 && v != std::floor(v)) {
      fail(source_, "value '" + std::string(tok.substr(0, 40)) + "' should be a whole number");
    }
    return v;
  }

  std::string_view body_;
  PlyFormat format_;
  const std::string& source_;
  std::size_t pos_ = 0;
};

// Smallest number of body bytes one instance of `e` can take, to bound counts before reading.
std::size_t min_instance_bytes(const Element& e, PlyFormat format) {
  std::size_t n = 0;
  for (const auto& p : e.properties) {
    n += format == PlyFormat::ascii ? 2 : scalar_size(p.is_list ? p.count_type : p.type);
  }
  return n;
}

int find_property(const Element& e, std::initializer_list<std::string_view> names) {
  for (std::string_view name : names) {
    for (std::size_t i = 0; i < e.properties.size(); ++i) {
      if (e.properties[i].name == name && !e.properties[i].is_list) return static_cast<int>(i);
    }
  }
  return -1;
}

std::uint8_t to_u8_color(double v, Scalar type) {
  // Float colours are in [0, 1]; integer colours in [0, 255].
  if (type == Scalar::f32 || type == Scalar::f64) v *= 255.0;
  if (!(v > 0)) return 0;  // also NaN
  return v >= 255 ? 255 : static_cast<std::uint8_t>(std::lround(v));
}

void read_vertices(const Element& e, BodyReader& in, PlyData& out, const std::string& source) {
  const int ix = find_property(e, {"x"}), iy = find_property(e, {"y"}), iz = find_property(e, {"z"});
  if (ix < 0 || iy < 0 || iz < 0) fail(source, "vertex element has no x y z properties");
  const int inx = find_property(e, {"nx", "normal_x"}), iny = find_property(e, {"ny", "normal_y"}),
            inz = find_property(e, {"nz", "normal_z"});
  const int ir = find_property(e, {"red", "r", "diffuse_red"}),
            ig = find_property(e, {"green", "g", "diffuse_green"}),
            ib = find_property(e, {"blue", "b", "diffuse_blue"});
  const int iu = find_property(e, {"texture_u", "s", "u"}), iv = find_property(e, {"texture_v", "t", "v"});
  const int ii = find_property(e, {"intensity"});
  const bool normals = inx >= 0 && iny >= 0 && inz >= 0;
  const bool colors = ir >= 0 && ig >= 0 && ib >= 0;
  const bool uvs = iu >= 0 && iv >= 0;
  core::Mesh& m = out.mesh;
  m.vertices.resize(e.count);
  if (normals) m.normals.resize(e.count);
  if (colors) m.colors.resize(e.count);
  if (uvs) m.uvs.resize(e.count);
  if (ii >= 0) out.intensities.resize(e.count);
  std::vector<double> values(e.properties.size());
  for (std::size_t i = 0; i < e.count; ++i) {
    for (std::size_t k = 0; k < e.properties.size(); ++k) {
      const Property& p = e.properties[k];
      if (!p.is_list) {
        values[k] = in.read(p.type);
        continue;
      }
      const double n = in.read(p.count_type);
      if (n < 0 || n > static_cast<double>(in.remaining())) fail(source, "vertex list length is corrupt");
      for (std::size_t j = 0; j < static_cast<std::size_t>(n); ++j) in.read(p.type);
    }
    m.vertices[i] = Eigen::Vector3d(values[ix], values[iy], values[iz]).cast<float>();
    if (normals) m.normals[i] = Eigen::Vector3d(values[inx], values[iny], values[inz]).cast<float>();
    if (colors) {
      m.colors[i] = {to_u8_color(values[ir], e.properties[ir].type),
                     to_u8_color(values[ig], e.properties[ig].type),
                     to_u8_color(values[ib], e.properties[ib].type)};
    }
    if (uvs) m.uvs[i] = Eigen::Vector2d(values[iu], values[iv]).cast<float>();
    if (ii >= 0) out.intensities[i] = static_cast<float>(values[ii]);
  }
}

void read_faces(const Element& e, BodyReader& in, PlyData& out, const std::string& source) {
  int list = -1;
  for (std::size_t k = 0; k < e.properties.size(); ++k) {
    const auto& p = e.properties[k];
    if (p.is_list && (p.name == "vertex_indices" || p.name == "vertex_index")) list = static_cast<int>(k);
  }
  if (list < 0) fail(source, "face element has no vertex_indices list");
  const std::size_t nv = out.mesh.vertices.size();
  out.mesh.triangles.reserve(e.count);
  std::vector<std::uint32_t> poly;
  for (std::size_t i = 0; i < e.count; ++i) {
    for (std::size_t k = 0; k < e.properties.size(); ++k) {
      const Property& p = e.properties[k];
      if (!p.is_list) {
        in.read(p.type);
        continue;
      }
      const double n = in.read(p.count_type);
      if (n < 0 || n > static_cast<double>(in.remaining())) {
        fail(source, "face " + std::to_string(i) + " list length is corrupt");
      }
      const auto count = static_cast<std::size_t>(n);
      if (static_cast<int>(k) != list) {
        for (std::size_t j = 0; j < count; ++j) in.read(p.type);
        continue;
      }
      poly.resize(count);
      for (std::size_t j = 0; j < count; ++j) {
        const double idx = in.read(p.type);
        if (!(idx >= 0) || idx >= static_cast<double>(nv)) {
          fail(source, "face " + std::to_string(i) + " refers to vertex " + std::to_string(idx) +
                           " but there are " + std::to_string(nv) + " vertices");
        }
        poly[j] = static_cast<std::uint32_t>(idx);
      }
      // Fan triangulation; faces with fewer than 3 vertices are dropped.
      for (std::size_t j = 1; j + 1 < count; ++j) {
        out.mesh.triangles.push_back({poly[0], poly[j], poly[j + 1]});
      }
    }
  }
}

void skip_element(const Element& e, BodyReader& in, const std::string& source) {
  // An element without properties occupies no bytes, however large its count: looping over
  // that count (up to 2^40) would only burn time (a fuzzer found this hang).
  if (e.properties.empty()) return;
  for (std::size_t i = 0; i < e.count; ++i) {
    for (const Property& p : e.properties) {
      if (!p.is_list) {
        in.read(p.type);
        continue;
      }
      const double n = in.read(p.count_type);
      if (n < 0 || n > static_cast<double>(in.remaining())) {
        fail(source, e.name + " list length is corrupt");
      }
      for (std::size_t j = 0; j < static_cast<std::size_t>(n); ++j) in.read(p.type);
    }
  }
}

}  // namespace

PlyData parse_ply(std::string_view content, const std::string& source) {
  const Header h = parse_header(content, source);
  BodyReader in(content.substr(h.body_offset), h.format, source);
  PlyData out;
  out.format = h.format;
  bool have_vertices = false;
  for (const Element& e : h.elements) {
    const std::size_t min_bytes = min_instance_bytes(e, h.format);
    if (min_bytes > 0 && e.count > in.remaining() / min_bytes) {
      fail(source, "element " + e.name + " count " + std::to_string(e.count) +
                       " cannot fit in the " + std::to_string(in.remaining()) + " bytes left");
    }
    if (e.name == "vertex" && !have_vertices) {
      read_vertices(e, in, out, source);
      have_vertices = true;
    } else if (e.name == "face" && have_vertices) {
      read_faces(e, in, out, source);
    } else if (e.name == "face") {
      fail(source, "face element comes before the vertex element");
    } else {
      skip_element(e, in, source);
    }
  }
  if (!have_vertices) fail(source, "has no vertex element");
  if (!in.at_end_of_data()) fail(source, "has data after the last element (header counts too small?)");
  return out;
}

core::Mesh read_ply_mesh(const std::filesystem::path& path) {
  return with_file_bytes(path, [&](std::string_view b) { return parse_ply(b, path.string()).mesh; });
}

core::Cloud read_ply_cloud(const std::filesystem::path& path) {
  return with_file_bytes(path, [&](std::string_view b) { return ply_to_cloud(parse_ply(b, path.string())); });
}

core::Cloud ply_to_cloud(PlyData d) {
  core::Cloud c;
  c.width = d.mesh.vertices.size();
  c.height = 1;
  c.positions = std::move(d.mesh.vertices);
  c.normals = std::move(d.mesh.normals);
  c.colors = std::move(d.mesh.colors);
  c.intensities = std::move(d.intensities);
  return c;
}

}  // namespace wsm::io
