// SPDX-License-Identifier: BSD-3-Clause
// `wsm depth`: depth preprocessing of seed 002 — `filter` (flying pixels at jump edges and
// edge-preserving smoothing, §IV-B) and `correct` (the online plane-based depth correction,
// §V-A: fitted on frames where known planes are seen, applied to others).
#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>

#include "commands.h"
#include "json_out.h"
#include "load_input.h"
#include "wsm/core/depth_to_cloud.h"
#include "wsm/io/dataset.h"
#include "wsm/io/file_access.h"
#include "wsm/io/file_error.h"
#include "wsm/io/image_io.h"
#include "wsm/io/intrinsics.h"
#include "wsm/io/pcd.h"
#include "wsm/scene/workspace_file.h"
#include "wsm/sensing/depth_filter.h"
#include "wsm/sensing/plane_depth_correction.h"

namespace fs = std::filesystem;

namespace wsm::cli {

namespace {

/// How depth inputs are read.
struct DepthInputOptions {
  std::string camera;          ///< intrinsics file; overrides a frame's own
  double depth_scale = 0.001;  ///< metres per raw unit of 16-bit images
};

/// One depth frame named on the command line.
struct DepthFrame {
  std::string name;    ///< for output file names
  std::string source;  ///< what the command line named
  core::ImageF32 depth;
  std::optional<core::PinholeCamera> camera;
  std::optional<core::Pose> T_world_camera;
};

bool is_cloud_file(const fs::path& p) { return p.extension() == ".pcd"; }

// The depth of an organized cloud in its camera frame (z of its points).
core::ImageF32 depth_of(const core::Cloud& cloud) {
  core::ImageF32 depth(static_cast<int>(cloud.width), static_cast<int>(cloud.height), 1,
                       std::numeric_limits<float>::quiet_NaN());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const float z = cloud.positions[i].z();
    if (std::isfinite(z) && z > 0) depth.data[i] = z;
  }
  return depth;
}

// A depth image file, an organized PCD, or a dataset folder (every frame of it that has depth).
std::vector<DepthFrame> load_depth_frames(const std::string& spec, const DepthInputOptions& opt) {
  std::vector<DepthFrame> frames;
  const fs::path path(spec);
  if (!fs::exists(path)) throw io::FileError(spec, "cannot open (no such file or folder)");
  if (fs::is_directory(path)) {
    const auto dataset = io::open_dataset(path);
    for (std::size_t i = 0; i < dataset->size(); ++i) {
      io::Frame f = dataset->read(i);
      DepthFrame d;
      d.source = spec;
      d.name = dataset->size() == 1 ? path.filename().string() : f.name;
      if (d.name.empty()) d.name = "frame_" + std::to_string(i);
      if (!f.depth.empty()) {
        d.depth = std::move(f.depth);
        d.camera = f.camera;
      } else if (f.cloud.is_organized()) {
        CameraCloud cc = camera_frame_cloud(std::move(f.cloud), spec);
        d.depth = depth_of(cc.cloud);
        d.camera = cc.camera;
      } else {
        throw io::FileError(
            spec, "frame " + f.name + " has no depth image (a stereo view? run wsm stereo first)");
      }
      d.T_world_camera = f.T_world_camera;
      frames.push_back(std::move(d));
    }
    if (frames.empty()) throw io::FileError(spec, "holds no frames");
  } else if (is_cloud_file(path)) {
    core::Cloud cloud = io::read_pcd(path);
    if (!cloud.is_organized()) {
      throw io::FileError(
          spec, "is not an organized cloud (height 1): depth filtering needs the image grid");
    }
    CameraCloud cc = camera_frame_cloud(std::move(cloud), spec);
    frames.push_back({path.stem().string(), spec, depth_of(cc.cloud), cc.camera, std::nullopt});
  } else {
    frames.push_back({path.stem().string(), spec,
                      io::read_depth_image(path, {.metres_per_unit = opt.depth_scale}),
                      std::nullopt, std::nullopt});
  }
  if (!opt.camera.empty()) {
    for (DepthFrame& f : frames) {
      f.camera = io::read_intrinsics(opt.camera, {.fallback_width = f.depth.width,
                                                  .fallback_height = f.depth.height})
                     .camera;
      if (f.camera->width != f.depth.width || f.camera->height != f.depth.height) {
        throw std::invalid_argument(
            "--camera " + opt.camera + " is for " + std::to_string(f.camera->width) + "x" +
            std::to_string(f.camera->height) + " images, but " + spec + " is " +
            std::to_string(f.depth.width) + "x" + std::to_string(f.depth.height));
      }
    }
  }
  return frames;
}

void add_input_options(CLI::App& cmd, DepthInputOptions& opt) {
  cmd.add_option("--camera", opt.camera,
                 "Intrinsics of the depth images (JSON, camera_info YAML, PCL XML or 3x3 text); "
                 "default: the frame's own");
  cmd.add_option("--depth-scale", opt.depth_scale,
                 "Metres per raw unit of 16-bit depth images (0.001 = mm)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
}

// ---- wsm depth filter -------------------------------------------------------------------------

struct FilterOptions {
  std::string input;
  DepthInputOptions in;
  std::string sensor = "tof";
  bool pseudo = false;
  bool no_smooth = false;
  double jump_sigmas = sensing::DepthFilterParams{}.jump_sigmas;
  double max_incidence_deg =
      sensing::DepthFilterParams{}.max_incidence_rad * 180 / std::numbers::pi;
  int radius = sensing::DepthFilterParams{}.smoothing_radius_px;
  std::string out;
};

// The grey level of each class in the mask PNG.
std::uint8_t class_grey(std::uint8_t c) {
  switch (static_cast<sensing::DepthClass>(c)) {
    case sensing::DepthClass::invalid:
      return 0;
    case sensing::DepthClass::kept:
      return 64;
    case sensing::DepthClass::smoothed:
      return 128;
    case sensing::DepthClass::pseudo:
      return 192;
    case sensing::DepthClass::flying_removed:
      return 255;
  }
  return 0;
}

fs::path classes_path(const fs::path& out) {
  return out.parent_path() / (out.stem().string() + ".classes.png");
}

void write_filtered(const fs::path& out, const sensing::DepthFilterResult& r,
                    const core::PinholeCamera& camera) {
  if (out.extension() == ".png") {
    io::write_depth_png(out, r.depth);
  } else if (out.extension() == ".pcd") {
    io::write_pcd(out, core::cloud_from_depth(r.depth, camera));
  } else {
    throw io::FileError(
        out.string(),
        "--out must end in .png (16-bit depth, millimetres) or .pcd (organized cloud)");
  }
  core::ImageU8 mask(r.classes.width, r.classes.height, 1);
  for (std::size_t i = 0; i < mask.data.size(); ++i) mask.data[i] = class_grey(r.classes.data[i]);
  io::write_image(classes_path(out), mask);
}

void print_filter(const nlohmann::json& j) {
  const auto& c = j["camera"];
  std::printf("input:     %s (%dx%d, fx %.1f px, camera %s)\n",
              j["input"].get<std::string>().c_str(), j["width"].get<int>(), j["height"].get<int>(),
              c["fx"].get<double>(), c["source"].get<std::string>().c_str());
  const auto& p = j["params"];
  std::printf(
      "noise:     %s model, sigma %.1f mm at 1 m; jump test %.1f sigma, slopes up to %.0f deg\n",
      j["sensor"].get<std::string>().c_str(), 1e3 * p["sigma_at_1m_m"].get<double>(),
      p["jump_sigmas"].get<double>(), p["max_incidence_deg"].get<double>());
  const double valid = std::max(1.0, j["input_valid"].get<double>());
  std::printf("valid:     %zu pixels\n", j["input_valid"].get<std::size_t>());
  std::printf("flying:    %zu (%.2f %% of valid), %s\n", j["flying"].get<std::size_t>(),
              100 * j["flying"].get<double>() / valid,
              j["pseudo"].get<std::size_t>() > 0 ? "snapped to pseudo measurements" : "removed");
  std::printf("smoothed:  %zu (%.1f %% of valid), mean change %.2f mm\n",
              j["smoothed"].get<std::size_t>(), 100 * j["smoothed"].get<double>() / valid,
              j["mean_abs_smoothing_mm"].get<double>());
  std::printf("changed:   %zu pixels\n", j["changed"].get<std::size_t>());
  if (j.contains("out")) {
    std::printf(
        "wrote:     %s and %s (classes: 0 none, 64 kept, 128 smoothed, 192 pseudo, 255 flying "
        "removed)\n",
        j["out"].get<std::string>().c_str(), j["classes_out"].get<std::string>().c_str());
  }
  std::printf("timing:    %s\n", timing_text(j["timing_ms"]).c_str());
}

void add_filter(CLI::App& depth, const GlobalOptions& global) {
  auto* cmd = depth.add_subcommand(
      "filter", "Remove flying pixels at jump edges and smooth the depth (seed 002 IV-B)");
  auto opt = std::make_shared<FilterOptions>();
  cmd->add_option("INPUT", opt->input,
                  "A depth image (16-bit PNG, float TIFF), an organized PCD (depth = z), or a "
                  "dataset view folder")
      ->required();
  add_input_options(*cmd, opt->in);
  cmd->add_option("--sensor", opt->sensor,
                  "Noise model: tof (4 mm + 2 mm/m) | kinect (1.5 mm + 2.8 mm/m^2 z^2)")
      ->capture_default_str()
      ->check(CLI::IsMember({"tof", "kinect"}));
  cmd->add_flag("--pseudo", opt->pseudo,
                "Snap flying pixels to the nearer neighbouring surface instead of removing them");
  cmd->add_flag("--no-smooth", opt->no_smooth,
                "Only find flying pixels; leave the others as measured");
  cmd->add_option("--jump-sigmas", opt->jump_sigmas, "Noise sigmas of a jump between neighbours")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--max-incidence", opt->max_incidence_deg,
                  "Slopes up to this many degrees are never jump edges")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 89.9));
  cmd->add_option("--radius", opt->radius, "Smoothing window radius, pixels (1 ... 7)")
      ->capture_default_str()
      ->check(CLI::Range(1, 7));
  cmd->add_option(
      "--out", opt->out,
      "Write the filtered depth: .png (16-bit, mm) or .pcd (organized cloud), and the classes as "
      "<stem>.classes.png beside it");
  cmd->footer(
      "A pixel is flying when it has a neighbour across a jump edge (a depth difference beyond the "
      "sensor's\n"
      "noise and the largest step of a slanted surface) and lies between two surfaces, or borders "
      "such a\n"
      "pixel with the other surface within 2 pixels. Without intrinsics (--camera, a PCD or a view "
      "folder)\n"
      "a depth image is taken as f = 525 px at 640 px wide (warned).\n"
      "Examples:\n"
      "  wsm sim --sensor tof --views 1 --out /tmp/tof && wsm depth filter /tmp/tof/view_00 --out "
      "/tmp/f.png\n"
      "  wsm depth filter frame-000000.depth.png --camera camera-intrinsics.txt --sensor kinect "
      "--json");
  cmd->callback([opt, &global] {
    core::StageTimer timer;
    auto load = timer.scope("load");
    std::vector<DepthFrame> frames = load_depth_frames(opt->input, opt->in);
    load.stop();
    if (frames.size() != 1) {
      throw std::invalid_argument(opt->input + " holds " + std::to_string(frames.size()) +
                                  " frames; name one view folder or file");
    }
    DepthFrame& f = frames[0];
    std::string camera_source = !opt->in.camera.empty() ? "file" : f.camera ? "input" : "default";
    if (!f.camera) {
      const double fpx = 525.0 * f.depth.width / 640.0;
      f.camera = core::PinholeCamera{
          fpx,           fpx,           (f.depth.width - 1) / 2.0, (f.depth.height - 1) / 2.0,
          f.depth.width, f.depth.height};
      spdlog::warn(
          "{}: no intrinsics (--camera); taking f = {:.0f} px, the principal point at the centre",
          opt->input, fpx);
    }
    sensing::DepthFilterParams params;
    params.noise = opt->sensor == "kinect" ? sensing::DepthNoiseModel::kinect()
                                           : sensing::DepthNoiseModel::time_of_flight();
    params.jump_sigmas = opt->jump_sigmas;
    params.max_incidence_rad = opt->max_incidence_deg * std::numbers::pi / 180;
    params.flying =
        opt->pseudo ? sensing::FlyingPixelAction::pseudo : sensing::FlyingPixelAction::remove;
    params.smooth = !opt->no_smooth;
    params.smoothing_radius_px = opt->radius;
    sensing::DepthFilterResult r;
    {
      auto stage = timer.scope("filter");
      r = sensing::filter_depth(f.depth, *f.camera, params);
    }
    nlohmann::json j;
    j["input"] = opt->input;
    j["width"] = f.depth.width;
    j["height"] = f.depth.height;
    j["camera"] = {{"fx", f.camera->fx},
                   {"fy", f.camera->fy},
                   {"cx", f.camera->cx},
                   {"cy", f.camera->cy},
                   {"source", camera_source}};
    j["sensor"] = opt->sensor;
    j["params"] = {{"jump_sigmas", params.jump_sigmas},
                   {"max_incidence_deg", opt->max_incidence_deg},
                   {"sigma_at_1m_m", params.noise.sigma_at(1.0)},
                   {"flying", std::string(sensing::to_string(params.flying))},
                   {"smooth", params.smooth},
                   {"smoothing_radius_px", params.smoothing_radius_px}};
    j["input_valid"] = r.input_valid;
    j["flying"] = r.flying;
    j["pseudo"] = r.pseudo;
    j["smoothed"] = r.smoothed;
    j["changed"] = r.changed;
    const double valid = static_cast<double>(std::max<std::size_t>(r.input_valid, 1));
    j["flying_fraction"] = static_cast<double>(r.flying) / valid;
    j["smoothed_fraction"] = static_cast<double>(r.smoothed) / valid;
    j["mean_abs_smoothing_mm"] = 1e3 * r.mean_abs_smoothing_m;
    if (!opt->out.empty()) {
      auto stage = timer.scope("write");
      write_filtered(opt->out, r, *f.camera);
      j["out"] = opt->out;
      j["classes_out"] = classes_path(opt->out).string();
    }
    j["timing_ms"] = timings_json(timer);
    if (global.json)
      std::cout << j.dump(2) << '\n';
    else if (!global.quiet)
      print_filter(j);
  });
}

// ---- wsm depth correct ------------------------------------------------------------------------

struct CorrectOptions {
  std::vector<std::string> fit, apply;
  DepthInputOptions in;
  std::vector<double> planes;  ///< A B C D per --plane
  std::string workspace;
  std::string model;  ///< a saved correction.json instead of fitting
  int degree = sensing::DepthCorrectionParams{}.degree;
  bool no_scale = false;
  double tolerance_m = sensing::DepthCorrectionParams{}.select_tolerance_m;
  std::string out;
};

// A plane of the world frame in the camera frame of T_world_camera, bounds included.
core::Plane to_camera(const core::Plane& world, const core::Pose& T_world_camera) {
  const core::Pose T_camera_world = T_world_camera.inverse();
  core::Plane p = world;
  p.normal = T_camera_world.linear() * world.normal;
  p.offset = world.offset + world.normal.dot(T_world_camera.translation());
  for (Eigen::Vector3d& v : p.bounds.hull) v = T_camera_world * v;
  p.bounds.T_frame_box = T_camera_world * world.bounds.T_frame_box;
  return p;
}

std::vector<core::Plane> planes_from_options(const std::vector<double>& abcd) {
  if (abcd.size() % 4 != 0)
    throw std::invalid_argument("--plane takes four numbers A B C D (A x + B y + C z + D = 0)");
  std::vector<core::Plane> planes;
  for (std::size_t i = 0; i < abcd.size(); i += 4) {
    const Eigen::Vector3d n(abcd[i], abcd[i + 1], abcd[i + 2]);
    const double norm = n.norm();
    if (!(std::isfinite(norm) && norm > 0 && std::isfinite(abcd[i + 3]))) {
      throw std::invalid_argument("--plane " + std::to_string(i / 4 + 1) +
                                  ": A B C must be finite and not all 0, D finite");
    }
    core::Plane p;
    p.normal = n / norm;
    p.offset = abcd[i + 3] / norm;
    planes.push_back(p);
  }
  return planes;
}

nlohmann::json model_json(const sensing::DepthCorrectionModel& m) {
  return {{"width", m.width},
          {"height", m.height},
          {"degree", m.degree},
          {"coefficients", m.coefficients},
          {"scale", m.scale}};
}

sensing::DepthCorrectionModel read_model(const std::string& path) {
  const std::string text = io::read_file(path);
  try {
    const nlohmann::json j = nlohmann::json::parse(text).at("model");
    sensing::DepthCorrectionModel m;
    m.width = j.at("width").get<int>();
    m.height = j.at("height").get<int>();
    m.degree = j.at("degree").get<int>();
    m.coefficients = j.at("coefficients").get<std::vector<double>>();
    m.scale = j.at("scale").get<double>();
    return m;
  } catch (const nlohmann::json::exception& e) {
    throw io::FileError(path, std::string("is not a wsm depth correction (") + e.what() + ")");
  }
}

void print_correct(const nlohmann::json& j) {
  if (j.contains("fit")) {
    const auto& f = j["fit"];
    std::printf(
        "fit:       %s on %zu frame(s): %zu of %zu candidate pixels are inliers, %d iterations\n",
        f["status"].get<std::string>().c_str(), f["frames"].size(), f["inliers"].get<std::size_t>(),
        f["candidates"].get<std::size_t>(), f["iterations"].get<int>());
    if (!f["detail"].get<std::string>().empty())
      std::printf("           %s\n", f["detail"].get<std::string>().c_str());
    for (const auto& p : f["planes"]) {
      std::printf("  frame %zu plane %zu (%s): %zu candidates, %zu inliers, rms %.2f -> %.2f mm\n",
                  p["frame"].get<std::size_t>(), p["plane"].get<std::size_t>(),
                  p["name"].get<std::string>().c_str(), p["candidates"].get<std::size_t>(),
                  p["inliers"].get<std::size_t>(), p["rms_before_mm"].get<double>(),
                  p["rms_after_mm"].get<double>());
    }
    for (const auto& n : f["notes"]) std::printf("  note: %s\n", n.get<std::string>().c_str());
    std::printf("residual:  rms %.2f -> %.2f mm over the planes' inliers\n",
                f["rms_before_mm"].get<double>(), f["rms_after_mm"].get<double>());
    std::printf("size:      |dz| median %.2f mm, max %.2f mm over the fit frames\n",
                f["median_abs_correction_mm"].get<double>(),
                f["max_abs_correction_mm"].get<double>());
  }
  const auto& m = j["model"];
  std::printf("model:     dz = ");
  static const char* terms[] = {"", " x", " y", " x^2", " x y", " y^2"};
  const auto c = m["coefficients"].get<std::vector<double>>();
  for (std::size_t k = 0; k < c.size() && k < 6; ++k)
    std::printf(k ? " %+.2f mm%s" : "%.2f mm%s", 1e3 * c[k], terms[k]);
  std::printf(" %+.5f z  (x, y in [-1, 1] over %dx%d)\n", m["scale"].get<double>(),
              m["width"].get<int>(), m["height"].get<int>());
  for (const auto& a : j["applied"]) {
    std::printf("corrected: %s -> %s (|dz| median %.2f mm, max %.2f mm)\n",
                a["input"].get<std::string>().c_str(), a["out"].get<std::string>().c_str(),
                a["median_abs_correction_mm"].get<double>(),
                a["max_abs_correction_mm"].get<double>());
  }
  if (j.contains("model_out"))
    std::printf("wrote:     %s\n", j["model_out"].get<std::string>().c_str());
  std::printf("timing:    %s\n", timing_text(j["timing_ms"]).c_str());
}

void add_correct(CLI::App& depth, const GlobalOptions& global) {
  auto* cmd = depth.add_subcommand(
      "correct",
      "Fit a depth correction to known planes and apply it to other frames (seed 002 V-A)");
  auto opt = std::make_shared<CorrectOptions>();
  cmd->add_option("--fit", opt->fit,
                  "Frames to fit on: depth images, organized PCDs or dataset view folders");
  cmd->add_option("--apply", opt->apply, "Frames to correct (written to --out)");
  add_input_options(*cmd, opt->in);
  cmd->add_option(
         "--plane", opt->planes,
         "A known plane A B C D in the fit frames' camera frame (A x + B y + C z + D = 0); repeat")
      ->expected(4)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  cmd->add_option("--workspace", opt->workspace,
                  "Known planes from a workspace (workspace.json folder, or a wsm sim folder: its "
                  "table, floor, wall); "
                  "the fit frames need camera poses");
  cmd->add_option("--model", opt->model, "Apply a saved correction.json instead of fitting");
  cmd->add_option("--degree", opt->degree, "Degree of the pixel polynomial, 0 ... 2")
      ->capture_default_str()
      ->check(CLI::Range(0, 2));
  cmd->add_flag("--no-scale", opt->no_scale, "Fit no error proportional to depth");
  cmd->add_option("--tolerance", opt->tolerance_m,
                  "Selection band around a plane at 0 m, metres (+3 % of depth)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--out", opt->out,
                  "Folder for correction.json and the corrected frames (<name>.depth.png, mm)");
  cmd->footer(
      "The model: z_measured = z + dz, dz = polynomial in the normalized pixel coordinates x, y in "
      "[-1, 1]\n"
      "plus s * z; a frame is corrected by z = (z_measured - polynomial) / (1 + s). Terms the "
      "plane pixels\n"
      "cannot fix are dropped and said so (a plane seen at one depth cannot tell s from the "
      "offset).\n"
      "Examples:\n"
      "  wsm sim --sensor tof --views 2 --out /tmp/tof\n"
      "  wsm depth correct --workspace /tmp/tof --fit /tmp/tof/view_00 --apply /tmp/tof/view_01 "
      "--out /tmp/corr\n"
      "  wsm depth correct --fit wall.png --camera k.yaml --plane 0 0 -1 1.5 --out /tmp/corr\n"
      "  wsm depth correct --model /tmp/corr/correction.json --apply later.png --out /tmp/corr2");
  cmd->callback([opt, &global] {
    if (opt->model.empty() == opt->fit.empty()) {
      throw std::invalid_argument(
          "give --fit FRAME... (with --plane or --workspace), or --model correction.json");
    }
    if (!opt->fit.empty() && opt->planes.empty() && opt->workspace.empty()) {
      throw std::invalid_argument(
          "--fit needs the known planes: --plane A B C D (camera frame) or --workspace DIR");
    }
    if (!opt->apply.empty() && opt->out.empty())
      throw std::invalid_argument("--apply needs --out DIR for the corrected frames");
    core::StageTimer timer;
    nlohmann::json j;
    sensing::DepthCorrectionModel model;
    if (!opt->model.empty()) {
      model = read_model(opt->model);
      j["model_in"] = opt->model;
    } else {
      auto load = timer.scope("load");
      const std::vector<core::Plane> given = planes_from_options(opt->planes);
      std::vector<scene::ModelPlane> world;
      if (!opt->workspace.empty()) world = scene::load_workspace(opt->workspace).planes;
      std::vector<DepthFrame> frames;
      for (const std::string& spec : opt->fit) {
        for (DepthFrame& f : load_depth_frames(spec, opt->in)) frames.push_back(std::move(f));
      }
      std::vector<sensing::PlaneDepthFrame> fit_frames;
      std::vector<std::string> names;
      for (const DepthFrame& f : frames) {
        if (!f.camera) throw std::invalid_argument(f.source + " has no intrinsics: give --camera");
        if (f.camera->width != frames[0].camera->width ||
            f.camera->height != frames[0].camera->height || f.camera->fx != frames[0].camera->fx ||
            f.camera->fy != frames[0].camera->fy || f.camera->cx != frames[0].camera->cx ||
            f.camera->cy != frames[0].camera->cy) {
          throw std::invalid_argument("the --fit frames must share one camera: " + f.source +
                                      " differs from " + frames[0].source);
        }
        sensing::PlaneDepthFrame pf{f.depth, given};
        names.clear();
        for (std::size_t k = 0; k < given.size(); ++k)
          names.push_back("plane " + std::to_string(k + 1));
        if (!world.empty()) {
          if (!f.T_world_camera) {
            throw std::invalid_argument(
                f.source +
                " has no camera pose: --workspace needs posed frames (a dataset "
                "view with pose.txt); give --plane in its camera frame instead");
          }
          for (const scene::ModelPlane& mp : world) {
            pf.planes.push_back(to_camera(mp.plane, *f.T_world_camera));
            names.push_back(mp.name);
          }
        }
        fit_frames.push_back(std::move(pf));
      }
      load.stop();
      sensing::DepthCorrectionParams params;
      params.degree = opt->degree;
      params.fit_scale = !opt->no_scale;
      params.select_tolerance_m = opt->tolerance_m;
      sensing::DepthCorrectionFit fit;
      {
        auto stage = timer.scope("fit");
        fit = sensing::fit_depth_correction(fit_frames, *frames[0].camera, params);
      }
      model = fit.model;
      nlohmann::json f;
      f["frames"] = opt->fit;
      f["status"] = std::string(core::to_string(fit.status.code));
      f["detail"] = fit.status.detail;
      f["degree"] = fit.degree;
      f["scale_fitted"] = fit.scale_fitted;
      f["notes"] = fit.notes;
      f["planes"] = nlohmann::json::array();
      for (const auto& p : fit.planes) {
        f["planes"].push_back({{"frame", p.frame},
                               {"plane", p.plane},
                               {"name", names.at(p.plane)},
                               {"candidates", p.candidates},
                               {"inliers", p.inliers},
                               {"rms_before_mm", 1e3 * p.rms_before_m},
                               {"rms_after_mm", 1e3 * p.rms_after_m}});
      }
      f["candidates"] = fit.candidates;
      f["inliers"] = fit.inliers;
      f["depth_spread_m"] = fit.depth_spread_m;
      f["rms_before_mm"] = 1e3 * fit.rms_before_m;
      f["rms_after_mm"] = 1e3 * fit.rms_after_m;
      f["median_abs_correction_mm"] = 1e3 * fit.median_abs_correction_m;
      f["max_abs_correction_mm"] = 1e3 * fit.max_abs_correction_m;
      f["iterations"] = fit.iterations;
      j["fit"] = f;
      if (fit.status.code == core::StatusCode::too_few_points ||
          fit.status.code == core::StatusCode::not_found) {
        j["model"] = model_json(model);
        j["applied"] = nlohmann::json::array();
        j["timing_ms"] = timings_json(timer);
        if (global.json)
          std::cout << j.dump(2) << '\n';
        else if (!global.quiet)
          print_correct(j);
        throw std::runtime_error("no correction fitted: " + fit.status.detail +
                                 " (are the planes in the frames' camera frame, and in view?)");
      }
    }
    j["model"] = model_json(model);
    j["applied"] = nlohmann::json::array();
    if (!opt->out.empty()) {
      auto stage = timer.scope("apply");
      fs::create_directories(opt->out);
      std::map<std::string, int> used;
      for (const std::string& spec : opt->apply) {
        for (const DepthFrame& f : load_depth_frames(spec, opt->in)) {
          const sensing::CorrectedDepth c = sensing::apply_depth_correction(f.depth, model);
          const int n = used[f.name]++;
          const fs::path out =
              fs::path(opt->out) / (f.name + (n ? "_" + std::to_string(n) : "") + ".depth.png");
          io::write_depth_png(out, c.depth);
          j["applied"].push_back({{"input", spec},
                                  {"out", out.string()},
                                  {"median_abs_correction_mm", 1e3 * c.median_abs_correction_m},
                                  {"max_abs_correction_mm", 1e3 * c.max_abs_correction_m}});
        }
      }
      const fs::path model_out = fs::path(opt->out) / "correction.json";
      nlohmann::json saved{
          {"format", "wsm-depth-correction"}, {"version", 1}, {"model", j["model"]}};
      if (j.contains("fit")) saved["fit"] = j["fit"];
      io::write_file_atomic(model_out, saved.dump(2) + "\n");
      j["model_out"] = model_out.string();
    }
    j["timing_ms"] = timings_json(timer);
    if (global.json)
      std::cout << j.dump(2) << '\n';
    else if (!global.quiet)
      print_correct(j);
  });
}

}  // namespace

void add_depth_register(CLI::App& depth, const GlobalOptions& global);

void add_depth_command(CLI::App& app, const GlobalOptions& global) {
  auto* cmd = app.add_subcommand(
      "depth", "Depth preprocessing: flying-pixel filter, plane-based depth correction, registration to colour");
  cmd->require_subcommand(1);
  add_filter(*cmd, global);
  add_correct(*cmd, global);
  add_depth_register(*cmd, global);
}

}  // namespace wsm::cli
