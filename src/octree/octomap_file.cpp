// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/octree/octomap_file.h"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <optional>
#include <sstream>

#include "wsm/core/format.h"
#include "wsm/io/file_access.h"
#include "wsm/io/file_error.h"

namespace wsm::octree {

namespace {

bool is_inner(std::uint32_t e) { return (e & Octree::kInner) != 0; }

/// Nodes OctoMap would hold: the root and every child that is not unknown.
std::size_t count_nodes(const Octree& t, std::uint32_t e) {
  if (!is_inner(e)) return 1;
  std::size_t n = 1;
  for (auto c : t.blocks()[e & ~Octree::kInner]) {
    if (is_inner(c) || static_cast<CellState>(c) != CellState::unknown) n += count_nodes(t, c);
  }
  return n;
}

/// OctoMap's node record: two bytes (children 0-3, then 4-7), two bits per child from the low
/// bit: bit 2i alone = free leaf, bit 2i+1 alone = occupied leaf, both = inner node, neither =
/// unknown (absent); then the records of the inner children, in child order.
void write_node(const Octree& t, std::uint32_t e, std::string& out) {
  const auto& block = t.blocks()[e & ~Octree::kInner];
  unsigned char bytes[2] = {0, 0};
  for (unsigned i = 0; i < 8; ++i) {
    const std::uint32_t c = block[i];
    unsigned bits = 0;
    if (is_inner(c)) {
      bits = 3;
    } else if (static_cast<CellState>(c) == CellState::occupied) {
      bits = 2;
    } else if (static_cast<CellState>(c) == CellState::empty) {
      bits = 1;
    }
    bytes[i / 4] = static_cast<unsigned char>(bytes[i / 4] | (bits << (2 * (i % 4))));
  }
  out.push_back(static_cast<char>(bytes[0]));
  out.push_back(static_cast<char>(bytes[1]));
  for (auto c : block) {
    if (is_inner(c)) write_node(t, c, out);
  }
}

}  // namespace

std::string to_octomap_bt(const Octree& tree) {
  // A root that is a single leaf has no binary record: OctoMap stores a tree of one free or
  // occupied node only as an inner root, so an unknown root is the empty tree and a known
  // one is written as a root whose eight children share its state.
  std::string data;
  std::size_t nodes = 0;
  const std::uint32_t root = tree.root();
  if (is_inner(root)) {
    nodes = count_nodes(tree, root);
    write_node(tree, root, data);
  } else if (static_cast<CellState>(root) != CellState::unknown) {
    nodes = 9;
    const unsigned bits = static_cast<CellState>(root) == CellState::occupied ? 2u : 1u;
    unsigned char byte = 0;
    for (unsigned i = 0; i < 4; ++i) byte = static_cast<unsigned char>(byte | (bits << (2 * i)));
    data.push_back(static_cast<char>(byte));
    data.push_back(static_cast<char>(byte));
  }
  std::ostringstream header;
  header.precision(17);
  header << "# Octomap OcTree binary file\n"
         << "# written by wsm (multi-resolution obstacle octree)\n"
         << "id OcTree\n"
         << "size " << nodes << "\n"
         << "res " << tree.resolution() << "\n"
         << "data\n";
  return header.str() + data;
}

void write_octomap_bt(const Octree& tree, const std::filesystem::path& path) {
  io::write_file_atomic(path, to_octomap_bt(tree));
}

namespace {

constexpr std::string_view kBinaryHeader = "# Octomap OcTree binary file";
// The first line of OctoMap's other format, .ot (full probabilities), named in the error so
// that a user who passed the wrong file learns why.
constexpr std::string_view kFullHeader = "# Octomap OcTree file";

struct BtHeader {
  double resolution_m = 0;
  std::uint64_t size = 0;  // nodes the header says the data holds
  std::size_t data_offset = 0;
};

/// A header value for an error message: at most 40 characters, unprintable bytes as '?', so
/// that random bytes give a readable message.
std::string shown(std::string_view v) {
  std::string out(v.substr(0, 40));
  for (char& c : out) {
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f) c = '?';
  }
  if (v.size() > 40) out += "...";
  return "'" + out + "'";
}

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

/// The line of `text` starting at `pos`, without its '\n'; `pos` moves past the '\n'.
std::string_view next_line(std::string_view text, std::size_t& pos) {
  const std::size_t end = text.find('\n', pos);
  const std::size_t stop = end == std::string_view::npos ? text.size() : end;
  const std::string_view line = text.substr(pos, stop - pos);
  pos = end == std::string_view::npos ? text.size() : end + 1;
  return line;
}

void check_resolution(double res, const std::string& src) {
  if (!std::isfinite(res) || res <= 0)
    throw io::FileError(src,
                        core::format_message("", "resolution ", res, " must be finite and > 0"));
}

/// OctoMap's text header: after the first line, lines of a keyword and a value until the line
/// "data", after whose '\n' the tree's bytes begin. OctoMap itself skips comments and unknown
/// keywords (with a warning), and a later line overrides an earlier one; so does this.
BtHeader parse_text_header(std::string_view bytes, const std::string& src) {
  std::size_t pos = 0;
  (void)next_line(bytes, pos);
  std::optional<std::string_view> id, size_text, res_text;
  bool data = false;
  while (pos < bytes.size()) {
    const std::string_view line = trim(next_line(bytes, pos));
    if (line.empty() || line.front() == '#') continue;
    std::size_t k = 0;
    while (k < line.size() && !is_space(line[k])) ++k;
    const std::string_view keyword = line.substr(0, k), value = trim(line.substr(k));
    if (keyword == "data") {
      data = true;
      break;
    }
    if (keyword == "id") id = value;
    if (keyword == "size") size_text = value;
    if (keyword == "res") res_text = value;
  }
  if (!data) throw io::FileError(src, "the header ends without a 'data' line (no tree follows)");
  if (!id) throw io::FileError(src, "the header has no 'id' line");
  if (!size_text) throw io::FileError(src, "the header has no 'size' line");
  if (!res_text) throw io::FileError(src, "the header has no 'res' line");
  // "1" is the tree type's number in OctoMap's first format; OctoMap still reads it as OcTree.
  if (*id != "OcTree" && *id != "1") {
    throw io::FileError(
        src, "id " + shown(*id) + " is not OcTree (only OctoMap's occupancy OcTree is read)");
  }
  BtHeader h;
  h.data_offset = pos;
  {
    const char* b = size_text->data();
    const char* e = b + size_text->size();
    const auto [p, ec] = std::from_chars(b, e, h.size);
    if (ec == std::errc::result_out_of_range)
      throw io::FileError(src, "size " + shown(*size_text) + " is too large");
    if (ec != std::errc() || p != e || b == e)
      throw io::FileError(src, "size " + shown(*size_text) + " is not a node count");
  }
  {
    const char* b = res_text->data();
    const char* e = b + res_text->size();
    const auto [p, ec] = std::from_chars(b, e, h.resolution_m);
    if (ec != std::errc() || p != e || b == e)
      throw io::FileError(src, "res " + shown(*res_text) + " is not a finite number");
    check_resolution(h.resolution_m, src);
  }
  return h;
}

/// OctoMap's first binary format, still read by OctoMap: no text, a little-endian int32 tree
/// type (3 = OcTree), the float64 resolution and the uint32 size, then the same tree bytes.
constexpr std::size_t kLegacyHeaderBytes = 16;

bool is_legacy(std::string_view bytes) {
  return bytes.size() >= kLegacyHeaderBytes && bytes[0] == 3 && bytes[1] == 0 && bytes[2] == 0 &&
         bytes[3] == 0;
}

std::uint64_t little_endian(std::string_view bytes, std::size_t at, std::size_t n) {
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < n; ++i)
    v |= static_cast<std::uint64_t>(static_cast<unsigned char>(bytes[at + i])) << (8 * i);
  return v;
}

BtHeader parse_legacy_header(std::string_view bytes, const std::string& src) {
  BtHeader h;
  h.resolution_m = std::bit_cast<double>(little_endian(bytes, 4, 8));
  h.size = little_endian(bytes, 12, 4);
  h.data_offset = kLegacyHeaderBytes;
  check_resolution(h.resolution_m, src);
  return h;
}

/// Decodes the node records (see write_node) into the builder's blocks, depth first. Each
/// record is two bytes read before any of its children's records, so a truncated or runaway
/// input ends at the input's end: the work and the blocks are bounded by its length.
class TreeDecoder {
 public:
  TreeDecoder(std::string_view data, const std::string& src) : data_(data), src_(src) {}

  /// The entry of the node at `depth` whose record starts at the read position; ORs the
  /// states of its subtree into `summary`.
  std::uint32_t node(int depth, std::uint8_t& summary) {
    if (data_.size() - pos_ < 2) {
      throw io::FileError(
          src_, core::format_message("", "the tree data is truncated: a node record at data byte ",
                                     pos_, " needs 2 bytes, ", data_.size() - pos_, " remain"));
    }
    const unsigned bits = static_cast<unsigned char>(data_[pos_]) |
                          (static_cast<unsigned>(static_cast<unsigned char>(data_[pos_ + 1])) << 8);
    const std::size_t record_at = pos_;
    pos_ += 2;
    Octree::Block entries{};
    std::uint8_t sub = 0;
    for (unsigned i = 0; i < 8; ++i) {
      const unsigned code = (bits >> (2 * i)) & 3u;
      CellState leaf = CellState::unknown;
      if (code == 1) leaf = CellState::empty;
      if (code == 2) leaf = CellState::occupied;
      if (code != 0) ++nodes_;
      if (code == 3) {
        // A finest cell has no children: a record giving it some is corrupt, and without
        // this check a runaway input would recurse as deep as it is long.
        if (depth + 1 >= Octree::kMaxDepth) {
          throw io::FileError(src_,
                              core::format_message("", "the node record at data byte ", record_at,
                                                   " gives children to a cell at depth ", depth + 1,
                                                   ", the finest (", Octree::kMaxDepth, ")"));
        }
        entries[i] = node(depth + 1, sub);
      } else {
        entries[i] = static_cast<std::uint32_t>(leaf);
        sub = static_cast<std::uint8_t>(sub | StateMask(leaf).bits);
      }
    }
    summary = static_cast<std::uint8_t>(summary | sub);
    // Eight equal leaves are one leaf in the builder's trees (and how the writer encodes a
    // known root); eight absent children (possible in OctoMap's format, never written by
    // OctoMap) say nothing, so that node is unknown.
    const bool uniform = std::all_of(entries.begin(), entries.end(), [&](std::uint32_t e) {
      return e == entries[0] && !is_inner(e);
    });
    if (uniform) return entries[0];
    if (blocks_.size() >= Octree::kInner)
      throw io::FileError(src_, "the tree has more inner nodes than this octree can index");
    blocks_.push_back(entries);
    summaries_.push_back(sub);
    return Octree::kInner | static_cast<std::uint32_t>(blocks_.size() - 1);
  }

  [[nodiscard]] std::size_t position() const { return pos_; }
  [[nodiscard]] std::uint64_t nodes() const { return nodes_; }

  /// The tree of `root` (an entry `node` returned) and the blocks decoded.
  [[nodiscard]] Octree take_tree(double resolution_m, std::uint32_t root) {
    if (!is_inner(root)) return Octree(resolution_m, static_cast<CellState>(root));
    Octree tree(resolution_m);
    tree.assign(root, std::move(blocks_), std::move(summaries_));
    return tree;
  }

 private:
  std::string_view data_;
  const std::string& src_;
  std::vector<Octree::Block> blocks_;
  std::vector<std::uint8_t> summaries_;
  std::size_t pos_ = 0;
  std::uint64_t nodes_ = 1;  // the root
};

}  // namespace

Octree from_octomap_bt(std::string_view bytes, const std::string& source_name) {
  const std::string& src = source_name;
  BtHeader h;
  if (bytes.substr(0, kBinaryHeader.size()) == kBinaryHeader) {
    h = parse_text_header(bytes, src);
  } else if (bytes.substr(0, kFullHeader.size()) == kFullHeader) {
    throw io::FileError(src, "is an OctoMap .ot file (full probabilities), not a binary .bt tree");
  } else if (is_legacy(bytes)) {
    h = parse_legacy_header(bytes, src);
  } else if (bytes.empty()) {
    throw io::FileError(src, "is empty, not an OctoMap .bt file");
  } else {
    throw io::FileError(src, "is not an OctoMap .bt file: the first line must start with \"" +
                                 std::string(kBinaryHeader) + "\"");
  }
  const std::string_view data = bytes.substr(h.data_offset);
  // size 0 is OctoMap's empty tree, whose data OctoMap does not read: anything there is not
  // part of a tree.
  if (h.size == 0) {
    if (!data.empty()) {
      throw io::FileError(
          src, core::format_message("", "the header says size 0 (an empty tree) but ", data.size(),
                                    " bytes of data follow"));
    }
    return Octree(h.resolution_m);
  }
  // Each two-byte record adds at most eight nodes to the root: a larger size cannot be true,
  // and saying so now is clearer than the truncation it would end in.
  const std::uint64_t most = 1 + 4 * static_cast<std::uint64_t>(data.size());
  if (h.size > most) {
    throw io::FileError(
        src, core::format_message("", "the header says size ", h.size, " but ", data.size(),
                                  " bytes of data hold at most ", most, " nodes"));
  }
  TreeDecoder dec(data, src);
  std::uint8_t summary = 0;
  const std::uint32_t root = dec.node(0, summary);
  if (dec.nodes() != h.size) {
    throw io::FileError(src, core::format_message("", "the header says size ", h.size,
                                                  " but the data holds ", dec.nodes(), " nodes"));
  }
  if (dec.position() != data.size()) {
    throw io::FileError(
        src, core::format_message("", "the data goes on for ", data.size() - dec.position(),
                                  " bytes after the tree's last node"));
  }
  return dec.take_tree(h.resolution_m, root);
}

Octree read_octomap_bt(const std::filesystem::path& path) {
  return from_octomap_bt(io::read_file(path), path.string());
}

}  // namespace wsm::octree
