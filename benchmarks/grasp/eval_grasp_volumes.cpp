// SPDX-License-Identifier: BSD-3-Clause
// Decomposition and bounding volumes on real data (issue 13's evaluation; prints tables, asserts
// nothing):
// - the four YCB meshes of ../shared/data/ycb_meshes_untextured, and the simulator's mug (known
//   radius and height), decomposed into primitives (seed 002 §IV-C) from area-weighted surface
//   samples: parts, their sizes, coverage, rms, time;
// - the real PCL table scenes of ../shared/data/pcl_table_scenes: table and clusters as `wsm
//   segment` finds them, each cluster's upright bounding volumes (§IV-B): the best one, every
//   candidate's score, time per cluster (median of repeated fits). In the milk scene, milk.pcd
//   is the carton's ground-truth segmentation: the fraction of its points the carton's volume
//   holds.
//   eval_grasp_volumes [--samples N] [--repeat R]
//                      [--split-ratio F] [--max-interior F] [--inlier-mm D] [--max-fit-points N]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "wsm/grasp/cluster_volume.h"
#include "wsm/grasp/decomposition.h"
#include "wsm/grasp/surface_samples.h"
#include "wsm/io/mesh_io.h"
#include "wsm/io/pcd.h"
#include "wsm/planes/extract_planes.h"
#include "wsm/segment/table_scene.h"
#include "wsm/sim/objects.h"

using namespace wsm;

namespace {

double elapsed_ms(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - since)
      .count();
}

std::string describe(const grasp::Primitive& p) {
  char buf[160];
  const Eigen::Vector3d c = p.T_frame_primitive.translation() * 1000;
  if (p.type == grasp::PrimitiveType::box) {
    std::snprintf(buf, sizeof buf, "box %5.1f x %5.1f x %5.1f mm at (%6.1f %6.1f %6.1f)",
                  p.size.x() * 1000, p.size.y() * 1000, p.size.z() * 1000, c.x(), c.y(), c.z());
  } else if (p.type == grasp::PrimitiveType::cylinder) {
    std::snprintf(buf, sizeof buf, "cylinder r %5.1f h %5.1f mm at (%6.1f %6.1f %6.1f)",
                  p.size.x() * 500, p.size.z() * 1000, c.x(), c.y(), c.z());
  } else {
    std::snprintf(buf, sizeof buf, "sphere r %5.1f mm at (%6.1f %6.1f %6.1f)", p.size.x() * 500,
                  c.x(), c.y(), c.z());
  }
  return buf;
}

void decompose_and_print(const std::string& name, const core::Mesh& mesh, std::size_t samples,
                         const grasp::DecompositionParams& params) {
  const auto pts = grasp::surface_samples(mesh, samples, 1);
  const auto t0 = std::chrono::steady_clock::now();
  const grasp::Decomposition d = grasp::decompose(pts, params);
  const double ms = elapsed_ms(t0);
  const auto single = grasp::fit_primitives(pts).front();
  const core::Bounds3 b = mesh.bounds();
  std::printf("%-28s mesh bounds %.1f x %.1f x %.1f mm\n", name.c_str(),
              1000 * (b.max.x() - b.min.x()), 1000 * (b.max.y() - b.min.y()),
              1000 * (b.max.z() - b.min.z()));
  std::printf(
      "%-28s %zu parts (%s), coverage %5.1f %% (%4.1f %% enclosed), rms %4.2f mm, %6.1f ms; one "
      "primitive: %s rms "
      "%4.2f mm\n",
      name.c_str(), d.parts.size(), std::string(grasp::to_string(d.status)).c_str(),
      100 * d.coverage, 100.0 * static_cast<double>(d.enclosed) / static_cast<double>(d.points),
      1000 * d.rms_m, ms, std::string(grasp::to_string(single.type)).c_str(), 1000 * single.rms_m);
  for (const auto& part : d.parts) {
    std::printf("    %-60s %5zu points, rms %4.2f mm\n", describe(part.primitive).c_str(),
                part.point_indices.size(), 1000 * part.primitive.rms_m);
  }
}

void table_scene(const std::filesystem::path& path, int repeat, const core::Cloud* truth) {
  const core::Cloud cloud = io::read_pcd(path);
  const planes::PlaneExtraction planes = planes::extract_planes(cloud, {});
  const segment::TableScene scene = segment::segment_table_scene(cloud, planes.planes);
  std::printf("\n%s: %zu finite points, %zu clusters\n", path.filename().string().c_str(),
              cloud.count_finite(), scene.clusters.size());
  if (scene.status != core::StatusCode::ok) {
    std::printf("  no table: %s\n", std::string(core::to_string(scene.status)).c_str());
    return;
  }
  const core::Plane& table = planes.planes[static_cast<std::size_t>(scene.table.index)].plane;
  std::printf("  table normal (%.3f %.3f %.3f), offset %.3f m\n", table.normal.x(),
              table.normal.y(), table.normal.z(), table.offset);
  std::printf("  %-3s %6s %7s %-62s %9s %9s %9s %8s\n", "k", "points", "top_mm", "best volume",
              "box_rms", "cyl_rms", "sph_rms", "ms");
  for (std::size_t k = 0; k < scene.clusters.size(); ++k) {
    std::vector<Eigen::Vector3d> pts;
    pts.reserve(scene.clusters[k].indices.size());
    for (const std::uint32_t i : scene.clusters[k].indices)
      pts.push_back(cloud.positions[i].cast<double>());
    std::vector<double> times;
    grasp::ClusterVolume v;
    for (int r = 0; r < repeat; ++r) {
      const auto t0 = std::chrono::steady_clock::now();
      v = grasp::fit_cluster_volume(pts, table);
      times.push_back(elapsed_ms(t0));
    }
    std::nth_element(times.begin(), times.begin() + static_cast<std::ptrdiff_t>(times.size() / 2),
                     times.end());
    double rms[3] = {-1, -1, -1};
    for (const auto& p : v.volumes) rms[static_cast<int>(p.type)] = 1000 * p.rms_m;
    std::printf("  %-3zu %6zu %7.1f %-62s %9.2f %9.2f %9.2f %8.3f\n", k, pts.size(),
                1000 * v.height_m, describe(v.best()).c_str(), rms[0], rms[1], rms[2],
                times[times.size() / 2]);
    std::printf("      %-62s the best volume's fitted surface (grasps go here)\n",
                describe(v.best_surface()).c_str());
    if (truth != nullptr) {
      std::size_t inside = 0, finite = 0;
      for (const auto& p : truth->positions) {
        if (!p.allFinite()) continue;
        ++finite;
        if (grasp::signed_distance(v.best(), p.cast<double>()) <= 0.002) ++inside;
      }
      if (static_cast<double>(inside) > 0.5 * static_cast<double>(finite)) {
        std::printf(
            "      ground truth (milk.pcd): %zu of %zu carton points (%.1f %%) within 2 mm of this "
            "volume\n",
            inside, finite, 100.0 * static_cast<double>(inside) / static_cast<double>(finite));
      }
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::size_t samples = 4000;
  int repeat = 21;
  grasp::DecompositionParams params;
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::strcmp(argv[i], "--split-ratio") == 0)
      params.split_volume_ratio = std::atof(argv[i + 1]);
    if (std::strcmp(argv[i], "--max-interior") == 0)
      params.max_interior_fraction = std::atof(argv[i + 1]);
    if (std::strcmp(argv[i], "--max-fit-points") == 0) {
      params.max_fit_points = static_cast<std::size_t>(std::atol(argv[i + 1]));
    }
    if (std::strcmp(argv[i], "--inlier-mm") == 0)
      params.inlier_distance_m = 0.001 * std::atof(argv[i + 1]);
    if (std::strcmp(argv[i], "--samples") == 0)
      samples = static_cast<std::size_t>(std::atol(argv[i + 1]));
    if (std::strcmp(argv[i], "--repeat") == 0) repeat = std::max(1, std::atoi(argv[i + 1]));
  }
  const std::filesystem::path data = WSM_BENCH_DATA_DIR;

  std::printf(
      "Decomposition (%zu surface samples per object; inlier %.1f mm, max interior %.2f, split "
      "ratio %.2f)\n",
      samples, 1000 * params.inlier_distance_m, params.max_interior_fraction,
      params.split_volume_ratio);
  sim::Random rng(7);
  const double r = 0.041, h = 0.095;
  const sim::ObjectModel mug = sim::make_mug_object("mug", r, h, false, rng);
  decompose_and_print("sim mug (r 41.0, h 95.0 mm)", mug.mesh, samples, params);
  const std::filesystem::path ycb = data / "ycb_meshes_untextured";
  if (!std::filesystem::exists(ycb)) {
    std::printf("shared data absent: %s\n", ycb.string().c_str());
  } else {
    for (const char* name : {"003_cracker_box_textured", "004_sugar_box_textured",
                             "005_tomato_soup_can_textured", "006_mustard_bottle_textured"}) {
      decompose_and_print(
          name, io::load_mesh(ycb / (std::string(name) + ".obj"), {.load_texture = false}), samples,
          params);
    }
  }

  std::printf(
      "\nBounding volumes of the clusters of the real PCL table scenes (time: median of %d fits)\n",
      repeat);
  const std::filesystem::path pcl = data / "pcl_table_scenes";
  if (!std::filesystem::exists(pcl)) {
    std::printf("shared data absent: %s\n", pcl.string().c_str());
    return 0;
  }
  table_scene(pcl / "table_scene_mug_stereo_textured.pcd", repeat, nullptr);
  const core::Cloud milk = io::read_pcd(pcl / "milk.pcd");
  table_scene(pcl / "milk_cartoon_all_small_clorox.pcd", repeat, &milk);
  return 0;
}
