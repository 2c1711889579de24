// SPDX-License-Identifier: BSD-3-Clause
// The wsm command: parses the command line, dispatches to a subcommand, and turns errors into
// one clear line and an exit status (0 ok, 1 failed, 2 bad usage).
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <stdexcept>

#include "commands.h"
#include "wsm/io/file_error.h"

namespace {

int run(int argc, char** argv) {
  CLI::App app{"wsm: a real-time model of a robot's tabletop workspace, and how to reach into it"};
  app.set_version_flag("--version", std::string("wsm ") + WSM_VERSION);
  app.require_subcommand(1);
  wsm::cli::GlobalOptions global;
  app.add_flag("--json", global.json, "Print results as JSON on stdout");
  app.add_flag("-q,--quiet", global.quiet, "Print nothing but errors");
  app.add_flag("-v,--verbose", global.verbosity, "More log output on stderr (repeat for more)");
  app.fallthrough();  // --json etc. may also follow the subcommand
  wsm::cli::add_info_command(app, global);
  wsm::cli::add_convert_command(app, global);
  wsm::cli::add_sim_command(app, global);
  wsm::cli::add_planes_command(app, global);
  wsm::cli::add_segment_command(app, global);
  wsm::cli::add_db_command(app, global);
  wsm::cli::add_recognize_command(app, global);
  wsm::cli::add_stereo_command(app, global);
  wsm::cli::add_calibrate_command(app, global);
  wsm::cli::add_depth_command(app, global);
  wsm::cli::add_octree_command(app, global);
  wsm::cli::add_register_command(app, global);
  wsm::cli::add_model_command(app, global);
  wsm::cli::add_access_command(app, global);
  wsm::cli::add_grasps_command(app, global);
  wsm::cli::add_plan_command(app, global);
  wsm::cli::add_robot_command(app, global);
  wsm::cli::add_view_command(app, global);
  wsm::cli::add_config_command(app, global);
  wsm::cli::add_demo_command(app, global);

  auto logger = spdlog::stderr_color_mt("wsm");
  spdlog::set_default_logger(logger);
  spdlog::set_pattern("wsm: %l: %v");
  // Runs after the options are parsed and before the chosen subcommand runs.
  app.parse_complete_callback([&global] {
    spdlog::set_level(global.quiet            ? spdlog::level::err
                      : global.verbosity >= 2 ? spdlog::level::trace
                      : global.verbosity == 1 ? spdlog::level::debug
                                              : spdlog::level::warn);
  });
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // CLI11 prints the message (or the help); a bad command line exits with 2, as documented,
    // whichever of CLI11's own codes the error carries.
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  } catch (const wsm::io::FileError& e) {  // bad input: exit 2, as a bad command line
    std::fprintf(stderr, "wsm: error: %s\n", e.what());
    return 2;
  } catch (const std::runtime_error& e) {  // e.g. no EGL display, objects that do not fit
    std::fprintf(stderr, "wsm: error: %s\n", e.what());
    return 1;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "wsm: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "wsm: internal error: %s\n", e.what());
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {  // e.g. the logger could not be created
    std::fprintf(stderr, "wsm: internal error: %s\n", e.what());
    return 1;
  }
}
