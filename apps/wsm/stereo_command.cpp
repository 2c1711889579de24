// SPDX-License-Identifier: BSD-3-Clause
// `wsm stereo`: dense disparity of a rectified pair (semi-global block matching), its depth and
// the organized cloud of the left camera.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "json_out.h"
#include "load_input.h"
#include "wsm/io/dataset.h"
#include "wsm/io/file_error.h"
#include "wsm/io/image_io.h"
#include "wsm/io/intrinsics.h"
#include "wsm/io/pcd.h"
#include "wsm/io/ply.h"
#include "wsm/sensing/stereo.h"
#include "wsm/sensing/stereo_calibration.h"

namespace wsm::cli {

namespace {

struct StereoOptions {
  std::vector<std::string> inputs;  ///< a view folder, or LEFT RIGHT
  std::size_t view = 0;
  std::string intrinsics;
  double baseline_m = 0;
  std::string rig;  ///< a calibrated rig (wsm calibrate stereo): the pair is raw and rectified here
  double min_depth_m = 0.3;
  double max_depth_m = 3.0;
  int min_disparity = 0;
  int num_disparities = 0;  ///< 0: from the depth range (calibrated), else 64
  int block_size = sensing::StereoParams{}.block_size_px;
  int uniqueness = sensing::StereoParams{}.uniqueness_ratio_percent;
  std::string mode = std::string(sensing::to_string(sensing::StereoParams{}.mode));
  std::string out;
  std::string disparity_out;
};

using StereoInput = StereoPairInput;

StereoInput load_stereo_input(const StereoOptions& opt) {
  StereoInput in;
  if (opt.inputs.size() == 1) {
    if (!opt.intrinsics.empty() || opt.baseline_m > 0 || !opt.rig.empty()) {
      throw std::invalid_argument("--intrinsics, --baseline and --rig are for LEFT RIGHT image pairs; a view folder has its own");
    }
    const auto dataset = io::open_dataset(opt.inputs[0]);
    if (opt.view >= dataset->size()) {
      throw std::invalid_argument("--view " + std::to_string(opt.view) + ": " + opt.inputs[0] + " has " +
                                  std::to_string(dataset->size()) + " views");
    }
    io::Frame f = dataset->read(opt.view);
    if (f.right.empty()) {
      throw io::FileError(opt.inputs[0], "is not a stereo view (no right.png and stereo.json; "
                                         "wsm sim --sensor stereo writes them)");
    }
    in.left = std::move(f.color);
    in.right = std::move(f.right);
    in.camera = f.camera;
    in.baseline_m = f.baseline_m;
  } else {
    if (!opt.rig.empty()) {
      if (!opt.intrinsics.empty() || opt.baseline_m > 0) {
        throw std::invalid_argument("--rig holds the intrinsics and the baseline; drop --intrinsics / --baseline");
      }
      // A raw pair of a calibrated rig: undistort and rectify, then match as any rectified pair.
      in = read_stereo_pair(opt.inputs[0], opt.inputs[1], "", 0);
      const sensing::StereoRectifier rectifier(sensing::read_stereo_rig(opt.rig));
      auto pair = rectifier.rectify(in.left, in.right);
      in.left = std::move(pair.left);
      in.right = std::move(pair.right);
      in.camera = rectifier.rig().rectified;
      in.baseline_m = rectifier.rig().baseline_m;
    } else {
      in = read_stereo_pair(opt.inputs[0], opt.inputs[1], opt.intrinsics, opt.baseline_m);
    }
  }
  return in;
}

sensing::StereoParams stereo_params(const StereoOptions& opt, const StereoInput& in) {
  sensing::StereoParams p;
  if (opt.num_disparities > 0) {
    p.min_disparity_px = opt.min_disparity;
    p.num_disparities = opt.num_disparities;
  } else if (in.camera) {
    p = sensing::StereoParams::for_depth_range(in.camera->fx, in.baseline_m, opt.min_depth_m, opt.max_depth_m);
  } else {
    p.min_disparity_px = opt.min_disparity;
  }
  p.block_size_px = opt.block_size;
  p.uniqueness_ratio_percent = opt.uniqueness;
  p.mode = opt.mode == "sgbm" ? sensing::StereoMode::sgbm
           : opt.mode == "hh" ? sensing::StereoMode::hh
                              : sensing::StereoMode::sgbm_3way;
  return p;
}

// Minimum, median and maximum of the finite values, or null when there are none.
nlohmann::json spread(const std::vector<float>& values) {
  std::vector<float> v;
  v.reserve(values.size());
  for (const float x : values) {
    if (std::isfinite(x)) v.push_back(x);
  }
  if (v.empty()) return nullptr;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  const double median = v[v.size() / 2];
  const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  return {{"min", *lo}, {"median", median}, {"max", *hi}};
}

void write_cloud(const std::string& path, const core::Cloud& cloud) {
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext == ".pcd") io::write_pcd(path, cloud, {io::PcdEncoding::binary_compressed});
  else if (ext == ".ply") io::write_ply(path, cloud);
  else throw io::FileError(path, "--out must end in .pcd or .ply");
}

void print_text(const nlohmann::json& j) {
  std::printf("input:     %s (%dx%dx%d", j["input"].get<std::string>().c_str(), j["width"].get<int>(),
              j["height"].get<int>(), j["channels"].get<int>());
  if (j.contains("baseline_m")) std::printf(", fx %.1f px, baseline %.3f m", j["fx_px"].get<double>(), j["baseline_m"].get<double>());
  std::printf(")\n");
  const auto& p = j["params"];
  const int d0 = p["min_disparity_px"].get<int>();
  std::printf("matcher:   %s, block %d px, disparities %d ... %d px\n", p["mode"].get<std::string>().c_str(),
              p["block_size_px"].get<int>(), d0, d0 + p["num_disparities"].get<int>() - 1);
  std::printf("disparity: %.1f %% of pixels valid", 100 * j["valid_fraction"].get<double>());
  if (!j["disparity_px"].is_null()) {
    const auto& d = j["disparity_px"];
    std::printf(", %.2f ... %.2f px (median %.2f)", d["min"].get<double>(), d["max"].get<double>(),
                d["median"].get<double>());
  }
  std::printf("\n");
  if (j.contains("depth_m")) {
    if (j["depth_m"].is_null()) {
      std::printf("depth:     none\n");
    } else {
      const auto& z = j["depth_m"];
      std::printf("depth:     %.3f ... %.3f m (median %.3f m), %d points in the cloud\n", z["min"].get<double>(),
                  z["max"].get<double>(), z["median"].get<double>(), j["points"].get<int>());
    }
  }
  if (j.contains("out")) std::printf("wrote:     %s\n", j["out"].get<std::string>().c_str());
  if (j.contains("disparity_out")) std::printf("wrote:     %s (disparity x 256, 0 = none)\n", j["disparity_out"].get<std::string>().c_str());
  std::printf("timing:    %s\n", timing_text(j["timing_ms"]).c_str());
}

}  // namespace

void add_stereo_command(CLI::App& app, const GlobalOptions& global) {
  auto* cmd = app.add_subcommand("stereo", "Dense disparity, depth and the organized cloud of a rectified stereo pair");
  auto opt = std::make_shared<StereoOptions>();
  cmd->add_option("INPUT", opt->inputs,
                  "A stereo view folder of wsm sim (left.png, right.png, stereo.json, intrinsics.json) or its "
                  "output folder; or LEFT RIGHT image files")
      ->required()
      ->expected(1, 2);
  cmd->add_option("--view", opt->view, "Which view of a wsm sim output folder")->capture_default_str();
  cmd->add_option("--intrinsics", opt->intrinsics, "Left camera intrinsics of a LEFT RIGHT pair (any format wsm info reads)");
  cmd->add_option("--rig", opt->rig, "A calibrated rig (wsm calibrate stereo) for a RAW pair: the images are undistorted "
                                     "and rectified first; the cloud is in the rectified left camera's frame")
      ->check(CLI::ExistingFile);
  cmd->add_option("--baseline", opt->baseline_m, "Baseline of a LEFT RIGHT pair, metres (the right camera along +x)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--min-depth", opt->min_depth_m, "Nearest depth searched, metres (sets the largest disparity)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--max-depth", opt->max_depth_m, "Farthest depth searched, metres (sets the smallest disparity)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--min-disparity", opt->min_disparity, "Smallest disparity, pixels (with --num-disparities, "
                                                         "instead of the depth range)");
  cmd->add_option("--num-disparities", opt->num_disparities,
                  "Disparities searched, a multiple of 16 (default: from the depth range, or 64 without a calibration)");
  cmd->add_option("--block-size", opt->block_size, "Matched block, odd pixels 1 ... 11")->capture_default_str();
  cmd->add_option("--uniqueness", opt->uniqueness, "Uniqueness margin, percent")->capture_default_str();
  cmd->add_option("--mode", opt->mode, "sgbm_3way (fastest) | sgbm (5 paths) | hh (8 paths, slow)")
      ->capture_default_str()
      ->check(CLI::IsMember({"sgbm_3way", "sgbm", "hh"}));
  cmd->add_option("--out", opt->out, "Write the organized, coloured cloud (.pcd or .ply; needs a calibration)");
  cmd->add_option("--disparity", opt->disparity_out, "Write the disparity as a 16-bit PNG, pixels x 256, 0 = none");
  cmd->footer(
      "The pair must be rectified (pixel (u, v) of the left image matches (u - d, v) of the\n"
      "right one), or raw with --rig. Depth z = fx * baseline / d; the cloud is in the (rectified)\n"
      "left camera's frame.\n"
      "Examples:\n"
      "  wsm sim --out /tmp/stereo --sensor stereo --views 1 && wsm stereo /tmp/stereo/view_00 --out cloud.pcd\n"
      "  wsm stereo left.png right.png --intrinsics left.yaml --baseline 0.12 --min-depth 0.5 --max-depth 5\n"
      "  wsm stereo raw_left.png raw_right.png --rig rig.yaml --out cloud.pcd   # rig from wsm calibrate stereo\n"
      "  wsm stereo left.png right.png --num-disparities 64 --disparity d.png   # no calibration: disparity only");
  cmd->callback([opt, &global] {
    if (opt->inputs.size() == 2 && opt->inputs[0] == opt->inputs[1]) {
      throw std::invalid_argument("LEFT and RIGHT are the same file: " + opt->inputs[0]);
    }
    if (!(opt->max_depth_m > opt->min_depth_m)) {
      throw std::invalid_argument("--max-depth must be greater than --min-depth");
    }
    core::StageTimer timer;
    auto load = timer.scope("load");
    const StereoInput in = load_stereo_input(*opt);
    load.stop();
    if (!opt->out.empty() && !in.camera) {
      throw std::invalid_argument("--out needs a calibration: a view folder, --rig, or --intrinsics with --baseline");
    }
    const sensing::StereoParams params = stereo_params(*opt, in);

    core::ImageF32 disparity;
    {
      auto stage = timer.scope("disparity");
      disparity = sensing::compute_disparity(in.left, in.right, params);
    }
    std::size_t valid = 0;
    for (const float d : disparity.data) valid += std::isnan(d) ? 0 : 1;

    nlohmann::json j;
    j["input"] = opt->inputs.size() == 1 ? opt->inputs[0] : opt->inputs[0] + " " + opt->inputs[1];
    j["width"] = in.left.width;
    j["height"] = in.left.height;
    j["channels"] = in.left.channels;
    j["params"] = {{"min_disparity_px", params.min_disparity_px}, {"num_disparities", params.num_disparities},
                   {"block_size_px", params.block_size_px}, {"uniqueness_ratio_percent", params.uniqueness_ratio_percent},
                   {"mode", std::string(sensing::to_string(params.mode))}};
    j["valid_fraction"] = static_cast<double>(valid) / static_cast<double>(disparity.data.size());
    j["disparity_px"] = spread(disparity.data);
    if (in.camera) {
      j["fx_px"] = in.camera->fx;
      j["baseline_m"] = in.baseline_m;
      core::Cloud cloud;
      {
        auto stage = timer.scope("cloud");
        cloud = sensing::disparity_to_cloud(disparity, in.left, *in.camera, in.baseline_m);
      }
      std::vector<float> z;
      z.reserve(cloud.size());
      for (const auto& p : cloud.positions) {
        if (p.allFinite()) z.push_back(p.z());
      }
      j["points"] = z.size();
      j["depth_m"] = spread(z);
      if (!opt->out.empty()) {
        auto stage = timer.scope("write");
        write_cloud(opt->out, cloud);
        j["out"] = opt->out;
      }
    }
    if (!opt->disparity_out.empty()) {
      auto stage = timer.scope("write disparity");
      // 1/256 px steps in 16 bits (the KITTI convention): write_depth_png stores round(d · 256).
      io::write_depth_png(opt->disparity_out, disparity, 1.0 / 256);
      j["disparity_out"] = opt->disparity_out;
    }
    j["timing_ms"] = timings_json(timer);
    if (global.json) std::cout << j.dump(2) << '\n';
    else if (!global.quiet) print_text(j);
    spdlog::debug("stage timings:\n{}", timer.table());
  });
}

}  // namespace wsm::cli
