// SPDX-License-Identifier: BSD-3-Clause
// `wsm depth register`: a depth camera's image re-projected into the colour camera beside it,
// with the extrinsics of `wsm calibrate depth-color`, so that depth and colour align pixel for
// pixel (as registered RGB-D data sets store them).
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "json_out.h"
#include "wsm/core/stage_timer.h"
#include "wsm/io/image_io.h"
#include "wsm/io/intrinsics.h"
#include "wsm/sensing/depth_registration.h"
#include "wsm/sensing/transform_file.h"

namespace wsm::cli {

void add_depth_register(CLI::App& parent, const GlobalOptions& global) {
  auto* cmd = parent.add_subcommand("register", "Re-project a depth image into the colour camera (depth-to-colour "
                                               "extrinsics of wsm calibrate depth-color)");
  struct Options {
    std::string depth, depth_camera, color_camera, extrinsics, out;
    double depth_scale = 0.001;
  };
  auto opt = std::make_shared<Options>();
  cmd->add_option("DEPTH", opt->depth, "The depth camera's image (16-bit, see --depth-scale; or 32-bit float metres)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--depth-camera", opt->depth_camera, "Depth camera intrinsics")->required()->check(CLI::ExistingFile);
  cmd->add_option("--color-camera", opt->color_camera, "Colour camera intrinsics")->required()->check(CLI::ExistingFile);
  cmd->add_option("--extrinsics", opt->extrinsics, "T_color_depth (wsm calibrate depth-color --out)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--depth-scale", opt->depth_scale, "Metres per unit of 16-bit depth images")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--out", opt->out, "Write the registered depth: 16-bit PNG, millimetres, the colour image's size")
      ->required();
  cmd->footer(
      "Example (after the wsm calibrate depth-color example):\n"
      "  wsm depth register /tmp/dc/depth_000.png --depth-camera /tmp/dc/depth.yaml --color-camera /tmp/dc/color.yaml \\\n"
      "    --extrinsics /tmp/dc/T_color_depth.yaml --out /tmp/dc/registered_000.png");
  cmd->callback([opt, &global] {
    const sensing::TransformRecord T = sensing::read_transform(opt->extrinsics);
    if (T.parent_frame != "color_camera" || T.child_frame != "depth_camera") {
      throw std::invalid_argument(opt->extrinsics + " holds " + T.parent_frame + " -> " + T.child_frame +
                                  ", not color_camera -> depth_camera (write it with wsm calibrate depth-color)");
    }
    const io::CameraInfo depth_camera = io::read_intrinsics(opt->depth_camera);
    const io::CameraInfo color_camera = io::read_intrinsics(opt->color_camera);
    core::StageTimer timer;
    io::DepthReadParams params;
    params.metres_per_unit = opt->depth_scale;
    auto load = timer.scope("load");
    const core::ImageF32 depth = io::read_depth_image(opt->depth, params);
    load.stop();
    auto reg_stage = timer.scope("register");
    const auto reg = sensing::register_depth_to_color(depth, depth_camera, color_camera, T.T_parent_child);
    reg_stage.stop();
    std::size_t valid = 0;
    for (const float z : reg.depth.data) valid += std::isfinite(z) ? 1 : 0;
    io::write_depth_png(opt->out, reg.depth);
    const nlohmann::json j{{"input", opt->depth},
                           {"source_valid", reg.source_valid},
                           {"projected", reg.projected},
                           {"width", reg.depth.width},
                           {"height", reg.depth.height},
                           {"registered_valid", valid},
                           {"registered_fraction", static_cast<double>(valid) / static_cast<double>(reg.depth.data.size())},
                           {"out", opt->out},
                           {"timing_ms", timings_json(timer)}};
    if (global.json) {
      std::cout << j.dump(2) << "\n";
    } else if (!global.quiet) {
      std::printf("depth:      %zu valid pixels, %zu land in the colour image\n", reg.source_valid, reg.projected);
      std::printf("registered: %dx%d, %.1f %% of the colour pixels have depth\n", reg.depth.width, reg.depth.height,
                  100.0 * static_cast<double>(valid) / static_cast<double>(reg.depth.data.size()));
      std::printf("wrote:      %s\n", opt->out.c_str());
      std::printf("timing:     %s\n", timing_text(j["timing_ms"]).c_str());
    }
  });
}

}  // namespace wsm::cli
