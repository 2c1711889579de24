// SPDX-License-Identifier: BSD-3-Clause
// `wsm config`: the configuration file of a whole cycle (every stage's parameters in one JSON
// file): print the defaults to start one from, or check a file before a long run uses it.
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "commands.h"
#include "wsm/cycle/config.h"

namespace wsm::cli {

void add_config_command(CLI::App& app, const GlobalOptions& global) {
  auto* cmd = app.add_subcommand(
      "config", "Print the default configuration of a whole cycle, or check a configuration file");
  struct Options {
    bool print_defaults = false;
    std::string check;
  };
  auto opt = std::make_shared<Options>();
  auto* print = cmd->add_flag(
      "--print-defaults", opt->print_defaults,
      "Print every stage's parameters with their defaults, as JSON keyed like the parameter "
      "structs (model.octree.finest_leaf_m)");
  auto* check =
      cmd->add_option(
             "--check", opt->check,
             "Read FILE as a configuration: unknown keys, wrong types and values a stage rejects "
             "are errors (exit status 2); keys not given keep their defaults")
          ->type_name("FILE");
  print->excludes(check);
  cmd->require_option(1);
  cmd->footer(
      "Examples:\n"
      "  wsm config --print-defaults > cycle.json   # then keep only the keys you change\n"
      "  wsm config --check cycle.json");
  cmd->callback([opt, &global] {
    if (opt->print_defaults) {
      // The defaults are the output asked for: printed even with --quiet.
      std::cout << cycle::config_to_json(cycle::CycleConfig{}) << '\n';
      return;
    }
    try {
      (void)cycle::load_config(opt->check);
    } catch (const std::invalid_argument& e) {
      // A file that is not a valid configuration is bad usage (exit status 2, main.cpp); a file
      // that cannot be read stays an io::FileError (exit status 1), as in every command.
      throw CLI::ValidationError(std::string("wsm: error: ") + e.what());
    }
    if (global.json) {
      std::cout << nlohmann::json{{"config", opt->check}, {"ok", true}}.dump(2) << '\n';
    } else if (!global.quiet) {
      std::printf("%s: ok\n", opt->check.c_str());
    }
  });
}

}  // namespace wsm::cli
