// SPDX-License-Identifier: BSD-3-Clause
// `wsm convert`: clouds and meshes between PCD and PLY, and RGB-D pairs / dataset frames to
// clouds.
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "load_input.h"
#include "wsm/io/file_error.h"
#include "wsm/io/pcd.h"
#include "wsm/io/ply.h"

namespace wsm::cli {

void add_convert_command(CLI::App& app, const GlobalOptions& global) {
  auto* cmd = app.add_subcommand("convert", "Convert clouds and meshes between PCD and PLY, or an RGB-D pair to a cloud");
  struct Options {
    std::string input, output, encoding;
    RgbdOptions rgbd;
  };
  auto opt = std::make_shared<Options>();
  cmd->add_option("INPUT", opt->input, "Input file or dataset folder (its first frame); omit with --depth");
  cmd->add_option("-o,--output", opt->output, "Output .pcd or .ply (written atomically)")->required();
  cmd->add_option("--encoding", opt->encoding,
                  "PCD: ascii | binary | binary_compressed (default); PLY: ascii | binary_little_endian (default) | binary_big_endian");
  opt->rgbd.add_to(*cmd);
  cmd->footer("Example:\n  wsm convert scan.pcd -o scan.ply --encoding ascii");
  cmd->callback([opt, &global] {
    LoadedInput in = load_input(opt->input, opt->rgbd);
    const std::string ext = std::filesystem::path(opt->output).extension().string();
    if (ext == ".pcd") {
      if (in.kind == InputKind::mesh) throw io::FileError(opt->output, "a mesh cannot be written as PCD; use .ply");
      io::PcdWriteParams p;
      if (opt->encoding == "ascii") p.encoding = io::PcdEncoding::ascii;
      else if (opt->encoding == "binary") p.encoding = io::PcdEncoding::binary;
      else if (opt->encoding.empty() || opt->encoding == "binary_compressed") p.encoding = io::PcdEncoding::binary_compressed;
      else throw std::invalid_argument("--encoding " + opt->encoding + " is not ascii, binary or binary_compressed");
      io::write_pcd(opt->output, in.cloud, p);
    } else if (ext == ".ply") {
      io::PlyWriteParams p;
      if (opt->encoding == "ascii") p.format = io::PlyFormat::ascii;
      else if (opt->encoding == "binary_big_endian") p.format = io::PlyFormat::binary_big_endian;
      else if (opt->encoding.empty() || opt->encoding == "binary_little_endian" || opt->encoding == "binary") p.format = io::PlyFormat::binary_little_endian;
      else throw std::invalid_argument("--encoding " + opt->encoding + " is not ascii, binary_little_endian or binary_big_endian");
      if (in.kind == InputKind::mesh) io::write_ply(opt->output, in.mesh, p);
      else io::write_ply(opt->output, in.cloud, p);
    } else {
      throw io::FileError(opt->output, "output must end in .pcd or .ply");
    }
    const std::size_t n = in.kind == InputKind::mesh ? in.mesh.vertices.size() : in.cloud.size();
    if (global.json) {
      std::cout << nlohmann::json{{"output", opt->output}, {"points", n}}.dump(2) << '\n';
    } else if (!global.quiet) {
      std::cout << "wrote " << opt->output << " (" << n << " points)\n";
    }
  });
}

}  // namespace wsm::cli
