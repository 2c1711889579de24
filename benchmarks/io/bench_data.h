// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The benchmark inputs: the PCL mug scene (640 x 480 binary_compressed) and the TUM RGB-D pair
// from ../shared/data, or, when those are absent, clouds and images made here of the same size.

#include <cmath>
#include <filesystem>
#include <string>

#include "wsm/core/image.h"
#include "wsm/io/image_io.h"
#include "wsm/io/pcd.h"

namespace wsm::bench {

inline std::filesystem::path data_dir() {
  if (const char* env = std::getenv("WSM_DATA_DIR")) return env;
  return WSM_BENCH_DATA_DIR;
}

/// A VGA binary_compressed PCD file: the mug scene when present, else a synthetic organized
/// wavy surface with colours written to the temp folder.
inline std::filesystem::path vga_pcd() {
  const auto real = data_dir() / "pcl_table_scenes/table_scene_mug_stereo_textured.pcd";
  if (std::filesystem::exists(real)) return real;
  const auto path = std::filesystem::temp_directory_path() / "wsm-bench-vga.pcd";
  if (!std::filesystem::exists(path)) {
    core::Cloud c = core::Cloud::organized(640, 480);
    c.colors.resize(c.size());
    for (std::size_t v = 0; v < 480; ++v) {
      for (std::size_t u = 0; u < 640; ++u) {
        const float z = 1.0f + 0.1f * std::sin(0.05f * static_cast<float>(u + v));
        if ((u * 7 + v * 3) % 10 == 0) continue;  // holes, as a real sensor has
        c.positions[c.index(u, v)] = {(static_cast<float>(u) - 320) / 525 * z, (static_cast<float>(v) - 240) / 525 * z, z};
        c.colors[c.index(u, v)] = {static_cast<std::uint8_t>(u), static_cast<std::uint8_t>(v), 128};
      }
    }
    io::write_pcd(path, c);
  }
  return path;
}

/// The TUM pair's depth and colour, or a synthetic pair written as PNGs.
struct RgbdFiles {
  std::filesystem::path depth, color;
  double metres_per_unit;
};

inline RgbdFiles vga_rgbd() {
  const auto dir = data_dir() / "tum_desk_rgbd_pair";
  if (std::filesystem::exists(dir / "1_depth.png")) return {dir / "1_depth.png", dir / "1.png", 1.0 / 5000};
  const auto tmp = std::filesystem::temp_directory_path();
  RgbdFiles f{tmp / "wsm-bench-depth.png", tmp / "wsm-bench-color.png", 0.001};
  if (!std::filesystem::exists(f.depth)) {
    core::ImageF32 d(640, 480, 1);
    core::ImageU8 c(640, 480, 3);
    for (int v = 0; v < 480; ++v)
      for (int u = 0; u < 640; ++u) {
        d.at(u, v) = 1.0f + 0.001f * static_cast<float>(u);
        c.at(u, v, 0) = static_cast<std::uint8_t>(u);
      }
    io::write_depth_png(f.depth, d, 0.001);
    io::write_image(f.color, c);
  }
  return f;
}

}  // namespace wsm::bench
