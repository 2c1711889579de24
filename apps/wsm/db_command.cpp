// SPDX-License-Identifier: BSD-3-Clause
// `wsm db build` / `wsm db info`: the object database of known objects (seed 002 §IV-A).
#include <spdlog/spdlog.h>

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "json_out.h"
#include "wsm/core/stage_timer.h"
#include "wsm/io/mesh_io.h"
#include "wsm/recognize/object_database.h"
#include "wsm/sim/objects.h"

namespace wsm::cli {

namespace {

struct DbBuildOptions {
  std::vector<std::string> meshes;
  std::string out;
  bool sim_catalog = false;
  bool textureless = false;
  double scale = 1.0;
  recognize::BuildParams params{};
};

nlohmann::json entry_json(const recognize::ObjectEntry& e) {
  std::size_t multi = 0;
  for (const std::uint32_t v : e.feature_views) multi += v > 1 ? 1 : 0;
  nlohmann::json access = nlohmann::json::array();
  for (const recognize::AccessDirection& a : e.access) {
    access.push_back({{"direction", vec3(a.direction)}, {"quality", a.quality}});
  }
  return {{"name", e.name},
          {"features", e.features.size()},
          {"features_seen_in_several_views", multi},
          {"views", e.views},
          {"height_m", e.height_m},
          {"radius_m", e.radius_m},
          {"textured", e.mesh.has_texture() || e.mesh.has_colors()},
          {"triangles", e.mesh.triangles.size()},
          {"accessible_directions", access},
          {"grasps", e.grasps.size()}};
}

void print_entries(const nlohmann::json& list) {
  std::printf("%-24s %9s %6s %9s %9s %6s %7s\n", "object", "features", "views", "height_m", "radius_m", "access",
              "grasps");
  for (const auto& e : list) {
    std::printf("%-24s %9d %6d %9.3f %9.3f %6zu %7d%s\n", e["name"].get<std::string>().c_str(), e["features"].get<int>(),
                e["views"].get<int>(), e["height_m"].get<double>(), e["radius_m"].get<double>(),
                e["accessible_directions"].size(), e["grasps"].get<int>(),
                e["textured"].get<bool>() ? "" : "  (no texture or colours: few SIFT features)");
  }
}

void add_build(CLI::App& parent, const GlobalOptions& global) {
  auto* cmd = parent.add_subcommand("build", "Render each textured model from many views and store its 3D SIFT features");
  auto opt = std::make_shared<DbBuildOptions>();
  cmd->add_option("meshes", opt->meshes, "Textured mesh files (OBJ, PLY, glTF, ...; metres unless --scale)");
  cmd->add_option("--out", opt->out, "Database folder to write")->required();
  auto* catalog = cmd->add_flag("--sim-catalog", opt->sim_catalog, "Add the known objects that `wsm sim` places");
  cmd->add_flag("--textureless", opt->textureless,
                "With --sim-catalog: its textureless variants (`wsm sim --textureless`; same names, plain "
                "colours, few SIFT features)")
      ->needs(catalog);
  cmd->add_option("--views", opt->params.views, "Views per object on a sphere")->capture_default_str()->check(CLI::Range(1, 5000));
  cmd->add_option("--distance", opt->params.distances_m, "Camera distances of the view spheres, metres (one or more)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--scale", opt->scale, "Multiplies mesh coordinates (0.001 for millimetres)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--gripper-opening", opt->params.gripper_max_opening_m,
                  "Largest jaw opening, metres: sets the default accessible directions and grasps")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->footer(
      "Each object's name is its file's stem; its frame is the mesh's own (objects standing on\n"
      "z = 0 get the right height). Examples:\n"
      "  wsm db build --sim-catalog --out db\n"
      "  wsm db build --sim-catalog --textureless --out db_plain\n"
      "  wsm db build cereal.obj can.ply --out db --views 120");
  cmd->callback([opt, &global] {
    if (opt->meshes.empty() && !opt->sim_catalog) {
      throw std::invalid_argument("name mesh files to add, or --sim-catalog for the simulator's known objects");
    }
    core::StageTimer timer;
    recognize::ObjectDatabase db;
    auto add = [&](const std::string& name, const core::Mesh& mesh) {
      if (db.find(name) >= 0) throw std::invalid_argument("two objects are called '" + name + "': rename a file");
      if (!mesh.has_texture() && !mesh.has_colors()) {
        spdlog::warn("{}: the mesh has no texture or colours; SIFT will find few or no features", name);
      }
      auto stage = timer.scope("render_and_detect");
      db.objects.push_back(recognize::build_object_entry(name, mesh, opt->params));
      if (!global.quiet && !global.json) {
        if (::isatty(2) == 1) {  // a progress line, rewritten in place
          std::fprintf(stderr, "\rdatabase: %zu objects, last %s (%zu features)%10s", db.objects.size(), name.c_str(),
                       db.objects.back().features.size(), "");
        } else {
          std::fprintf(stderr, "%s: %zu features\n", name.c_str(), db.objects.back().features.size());
        }
      }
    };
    if (opt->sim_catalog) {
      for (const sim::ObjectModel& m : opt->textureless ? sim::textureless_catalog() : sim::known_catalog()) {
        add(m.name, m.mesh);
      }
    }
    for (const std::string& path : opt->meshes) {
      core::Mesh mesh;
      {
        auto stage = timer.scope("load");
        mesh = io::load_mesh(path, {.scale = opt->scale});
      }
      add(std::filesystem::path(path).stem().string(), mesh);
    }
    if (!global.quiet && !global.json && ::isatty(2) == 1) std::fprintf(stderr, "\n");
    {
      auto stage = timer.scope("write");
      recognize::save_database(opt->out, db);
    }
    nlohmann::json list = nlohmann::json::array();
    for (const auto& e : db.objects) list.push_back(entry_json(e));
    const nlohmann::json j = {{"database", opt->out}, {"objects", list}, {"timing_ms", timings_json(timer)}};
    if (global.json) {
      std::cout << j.dump(2) << '\n';
    } else if (!global.quiet) {
      print_entries(list);
      std::printf("wrote %s (%zu objects); timing: %s\n", opt->out.c_str(), db.objects.size(),
                  timing_text(j["timing_ms"]).c_str());
    }
  });
}

void add_info(CLI::App& parent, const GlobalOptions& global) {
  auto* cmd = parent.add_subcommand("info", "List the objects of a database and their feature counts");
  auto dir = std::make_shared<std::string>();
  cmd->add_option("dir", *dir, "Database folder")->required();
  cmd->callback([dir, &global] {
    const recognize::ObjectDatabase db = recognize::load_database(*dir);
    nlohmann::json list = nlohmann::json::array();
    for (const auto& e : db.objects) list.push_back(entry_json(e));
    if (global.json) {
      std::cout << nlohmann::json{{"database", *dir}, {"version", recognize::kDatabaseVersion}, {"objects", list}}.dump(2)
                << '\n';
    } else if (!global.quiet) {
      std::printf("database: %s (format version %d, %zu objects)\n", dir->c_str(), recognize::kDatabaseVersion,
                  db.objects.size());
      print_entries(list);
    }
  });
}

}  // namespace

void add_db_command(CLI::App& app, const GlobalOptions& global) {
  auto* db = app.add_subcommand("db", "Build or inspect an object database");
  db->require_subcommand(1);
  add_build(*db, global);
  add_info(*db, global);
}

}  // namespace wsm::cli
