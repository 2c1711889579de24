// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The subcommands of the wsm tool. Each registers its options on the CLI11 app and runs when
// chosen; they only parse, load, call the library and print.

#include <CLI/CLI.hpp>

namespace wsm::cli {

/// Options every subcommand shares.
struct GlobalOptions {
  bool json = false;
  bool quiet = false;
  int verbosity = 0;
};

void add_info_command(CLI::App& app, const GlobalOptions& global);
void add_convert_command(CLI::App& app, const GlobalOptions& global);
void add_sim_command(CLI::App& app, const GlobalOptions& global);
void add_planes_command(CLI::App& app, const GlobalOptions& global);
void add_segment_command(CLI::App& app, const GlobalOptions& global);
void add_db_command(CLI::App& app, const GlobalOptions& global);
void add_recognize_command(CLI::App& app, const GlobalOptions& global);
void add_stereo_command(CLI::App& app, const GlobalOptions& global);
void add_octree_command(CLI::App& app, const GlobalOptions& global);
void add_register_command(CLI::App& app, const GlobalOptions& global);
void add_model_command(CLI::App& app, const GlobalOptions& global);
void add_access_command(CLI::App& app, const GlobalOptions& global);
void add_plan_command(CLI::App& app, const GlobalOptions& global);
void add_robot_command(CLI::App& app, const GlobalOptions& global);
void add_view_command(CLI::App& app, const GlobalOptions& global);
void add_config_command(CLI::App& app, const GlobalOptions& global);
void add_demo_command(CLI::App& app, const GlobalOptions& global);
void add_calibrate_command(CLI::App& app, const GlobalOptions& global);
void add_grasps_command(CLI::App& app, const GlobalOptions& global);
void add_depth_command(CLI::App& app, const GlobalOptions& global);

}  // namespace wsm::cli
