// SPDX-License-Identifier: BSD-3-Clause
// PCD v0.7 header parsing. Every count is checked before it is used to size anything, so that
// a hostile header cannot trigger a huge allocation or an overflow.
#include <cmath>
#include <limits>

#include "io/text_scan.h"
#include "wsm/io/file_error.h"
#include "wsm/io/pcd.h"

namespace wsm::io {

std::string_view to_string(PcdEncoding encoding) {
  switch (encoding) {
    case PcdEncoding::ascii: return "ascii";
    case PcdEncoding::binary: return "binary";
    case PcdEncoding::binary_compressed: return "binary_compressed";
  }
  return "unknown";
}

namespace {

constexpr std::size_t kMaxFields = 4096;
constexpr std::size_t kMaxCount = 1 << 20;
constexpr std::size_t kMaxPointSize = 1 << 24;

[[noreturn]] void fail(const std::string& source, const std::string& problem) {
  throw FileError(source, problem);
}

std::size_t to_size(const std::string& source, std::string_view key, std::string_view token) {
  std::uint64_t v = 0;
  if (!parse_uint(token, v) || v > std::numeric_limits<std::uint32_t>::max()) {
    fail(source, "header " + std::string(key) + " has '" + std::string(token) +
                     "', expected a whole number below 2^32");
  }
  return static_cast<std::size_t>(v);
}

}  // namespace

PcdHeader parse_pcd_header(std::string_view content, const std::string& source) {
  PcdHeader h;
  bool have_fields = false, have_size = false, have_type = false, have_count = false;
  bool have_width = false, have_points = false, have_data = false;
  std::vector<std::size_t> sizes, counts;
  std::vector<char> types;
  std::size_t pos = 0;
  while (pos < content.size() && !have_data) {
    std::size_t eol = content.find('\n', pos);
    if (eol == std::string_view::npos) eol = content.size();
    std::string_view line = content.substr(pos, eol - pos);
    pos = eol + 1;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    const std::vector<std::string_view> tok = split_ws(line, kMaxFields + 2);
    if (tok.empty() || tok[0].front() == '#') continue;
    const std::string_view key = tok[0];
    const std::size_t nvals = tok.size() - 1;
    if (key == "VERSION") {
      h.version = nvals > 0 ? std::string(tok[1]) : "";
    } else if (key == "FIELDS" || key == "COLUMNS") {
      if (nvals == 0 || nvals > kMaxFields) fail(source, "header FIELDS must list 1 to 4096 names");
      h.fields.clear();
      for (std::size_t i = 1; i < tok.size(); ++i) h.fields.push_back({std::string(tok[i])});
      have_fields = true;
    } else if (key == "SIZE") {
      sizes.clear();
      for (std::size_t i = 1; i < tok.size(); ++i) {
        const std::size_t s = to_size(source, key, tok[i]);
        if (s != 1 && s != 2 && s != 4 && s != 8) {
          fail(source, "header SIZE " + std::to_string(s) + " is not 1, 2, 4 or 8");
        }
        sizes.push_back(s);
      }
      have_size = true;
    } else if (key == "TYPE") {
      types.clear();
      for (std::size_t i = 1; i < tok.size(); ++i) {
        if (tok[i].size() != 1 || (tok[i][0] != 'F' && tok[i][0] != 'I' && tok[i][0] != 'U')) {
          fail(source, "header TYPE '" + std::string(tok[i]) + "' is not F, I or U");
        }
        types.push_back(tok[i][0]);
      }
      have_type = true;
    } else if (key == "COUNT") {
      counts.clear();
      for (std::size_t i = 1; i < tok.size(); ++i) {
        const std::size_t c = to_size(source, key, tok[i]);
        if (c == 0 || c > kMaxCount) fail(source, "header COUNT " + std::to_string(c) + " is out of range");
        counts.push_back(c);
      }
      have_count = true;
    } else if (key == "WIDTH") {
      if (nvals != 1) fail(source, "header WIDTH needs one value");
      h.width = to_size(source, key, tok[1]);
      have_width = true;
    } else if (key == "HEIGHT") {
      if (nvals != 1) fail(source, "header HEIGHT needs one value");
      h.height = to_size(source, key, tok[1]);
    } else if (key == "VIEWPOINT") {
      if (nvals != 7) fail(source, "header VIEWPOINT needs 7 values (tx ty tz qw qx qy qz)");
      for (int i = 0; i < 7; ++i) {
        if (!parse_double(tok[i + 1], h.viewpoint[i]) || !std::isfinite(h.viewpoint[i])) {
          fail(source, "header VIEWPOINT value '" + std::string(tok[i + 1]) + "' is not a number");
        }
      }
    } else if (key == "POINTS") {
      if (nvals != 1) fail(source, "header POINTS needs one value");
      h.points = to_size(source, key, tok[1]);
      have_points = true;
    } else if (key == "DATA") {
      if (nvals != 1) fail(source, "header DATA needs one value");
      if (tok[1] == "ascii") h.encoding = PcdEncoding::ascii;
      else if (tok[1] == "binary") h.encoding = PcdEncoding::binary;
      else if (tok[1] == "binary_compressed") h.encoding = PcdEncoding::binary_compressed;
      else fail(source, "DATA '" + std::string(tok[1]) + "' is not ascii, binary or binary_compressed");
      have_data = true;
      h.data_offset = std::min(pos, content.size());
    } else {
      fail(source, "unknown header line '" + std::string(line.substr(0, 60)) +
                       "' (is this a PCD file?)");
    }
  }
  if (!have_data) fail(source, "no DATA line: not a PCD file, or the header is truncated");
  if (!have_fields) fail(source, "header has no FIELDS line");
  if (!have_width) fail(source, "header has no WIDTH line");
  const std::size_t nf = h.fields.size();
  if (!have_size || sizes.size() != nf) fail(source, "header SIZE does not list one size per field");
  if (!have_type || types.size() != nf) fail(source, "header TYPE does not list one type per field");
  if (have_count && counts.size() != nf) fail(source, "header COUNT does not list one count per field");
  if (h.height == 0) fail(source, "header HEIGHT is 0");
  std::size_t offset = 0;
  for (std::size_t i = 0; i < nf; ++i) {
    PcdField& f = h.fields[i];
    f.size = sizes[i];
    f.type = types[i];
    f.count = have_count ? counts[i] : 1;
    if (f.type == 'F' && f.size != 4 && f.size != 8) {
      fail(source, "field '" + f.name + "' is a float of " + std::to_string(f.size) + " bytes");
    }
    f.offset = offset;
    offset += f.size * f.count;
    if (offset > kMaxPointSize) fail(source, "a point is larger than 16 MiB");
  }
  h.point_size = offset;
  // width and height are below 2^32 each, so the product fits in 64 bits.
  const std::uint64_t grid = static_cast<std::uint64_t>(h.width) * h.height;
  if (!have_points) h.points = static_cast<std::size_t>(grid);
  if (grid != h.points) {
    fail(source, "POINTS " + std::to_string(h.points) + " is not WIDTH*HEIGHT = " +
                     std::to_string(h.width) + "*" + std::to_string(h.height));
  }
  return h;
}

}  // namespace wsm::io
