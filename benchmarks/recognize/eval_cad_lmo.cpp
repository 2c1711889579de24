// SPDX-License-Identifier: BSD-3-Clause
// CAD matching on real images: LINEMOD-Occluded (BOP test scene 2, the 20 images in
// ../shared/data/bop_lmo_scene2) with its ground-truth 6D poses and CAD models. The data has no
// depth, so there are no 3D clusters: every model is searched over the whole image, for upright
// objects (the scene's objects stand on a table; their model +z is up) seen from above at
// 0.9-1.4 m. Per object: the detection rate (the estimated origin inside the object's visible
// box), the fraction within 5 px of mean 2D projection error, and within ADD < 0.1 diameter
// (ADD-S for the symmetric eggbox and glue, as BOP does).
//   eval_cad_lmo [--images N] [--threads T]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "wsm/io/dataset.h"
#include "wsm/io/mesh_io.h"
#include "wsm/recognize/cad_recognizer.h"

using namespace wsm;

namespace {

double mean_projection_error_px(const core::Mesh& m, const core::Pose& a, const core::Pose& b,
                                const core::PinholeCamera& cam) {
  double sum = 0;
  std::size_t n = 0;
  for (const Eigen::Vector3f& v : m.vertices) {
    const auto pa = cam.project(a * v.cast<double>()), pb = cam.project(b * v.cast<double>());
    if (!pa || !pb) continue;
    sum += (*pa - *pb).norm();
    ++n;
  }
  return n > 0 ? sum / static_cast<double>(n) : 1e9;
}

double add_error_m(const core::Mesh& m, const core::Pose& a, const core::Pose& b, bool symmetric) {
  std::vector<Eigen::Vector3d> pb;
  for (const Eigen::Vector3f& v : m.vertices) pb.push_back(b * v.cast<double>());
  double sum = 0;
  for (std::size_t i = 0; i < m.vertices.size(); ++i) {
    const Eigen::Vector3d x = a * m.vertices[i].cast<double>();
    if (!symmetric) {
      sum += (x - pb[i]).norm();
      continue;
    }
    double best = 1e18;  // ADD-S: the closest point of the other pose
    for (const Eigen::Vector3d& y : pb) best = std::min(best, (x - y).squaredNorm());
    sum += std::sqrt(best);
  }
  return sum / static_cast<double>(m.vertices.size());
}

struct PerObject {
  int n = 0, detected = 0, within_5px = 0, within_add = 0;
};

}  // namespace

int main(int argc, char** argv) {
  int images = 20, threads = 0;
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::strcmp(argv[i], "--images") == 0) images = std::atoi(argv[i + 1]);
    if (std::strcmp(argv[i], "--threads") == 0) threads = std::atoi(argv[i + 1]);
  }
  const std::filesystem::path root = std::filesystem::path(WSM_BENCH_DATA_DIR) / "bop_lmo_scene2";
  if (!std::filesystem::exists(root / "test/000002/scene_gt.json")) {
    std::printf("shared data absent: %s\n", root.string().c_str());
    return 77;
  }
  const std::vector<int> ids{1, 5, 6, 8, 9, 10, 11, 12};
  const std::map<int, std::string> names{{1, "ape"}, {5, "can"}, {6, "cat"}, {8, "driller"},
                                         {9, "duck"}, {10, "eggbox"}, {11, "glue"}, {12, "holepuncher"}};
  std::map<int, double> diameter;
  for (const io::BopModelInfo& info : io::read_bop_models_info(root / "models/models_info.json")) {
    diameter[info.object_id] = info.diameter_m;
  }
  recognize::ObjectDatabase db;
  for (const int id : ids) {
    char file[32];
    std::snprintf(file, sizeof file, "obj_%06d", id);
    recognize::ObjectEntry e;
    e.name = file;
    e.mesh = io::load_mesh(root / "models_eval" / (std::string(file) + ".ply"), {.scale = 0.001});
    db.objects.push_back(std::move(e));
  }
  const nlohmann::json gt_info = nlohmann::json::parse(std::ifstream(root / "test/000002/scene_gt_info.json"));
  const auto reader = io::open_dataset(root / "test/000002");
  recognize::CadRecognizeParams params;
  params.r_min_m = 0.9, params.r_max_m = 1.4;
  params.match.threads = threads;
  recognize::CadRecognizer rec(db, {}, params);
  // recognize's whole-image search: upright objects seen from latitudes 0-80°, roll within ±20°.
  std::map<int, PerObject> per;
  std::vector<double> times;
  double generation = 0, search = 0;
  const int count = std::min<int>(images, static_cast<int>(reader->size()));
  for (int f = 0; f < count; ++f) {
    const io::Frame frame = reader->read(static_cast<std::size_t>(f));
    const auto t0 = std::chrono::steady_clock::now();
    const recognize::CadRecognition r = rec.recognize({.image = &frame.color, .depth = nullptr, .camera = *frame.camera});
    times.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    generation += r.timing.generation_ms, search += r.timing.search_ms;
    const nlohmann::json& infos = gt_info.at(std::to_string(std::stoi(frame.name)));
    for (std::size_t g = 0; g < frame.objects.size(); ++g) {
      const io::GroundTruthObject& o = frame.objects[g];
      const auto& box = infos.at(g).at("bbox_visib");
      if (infos.at(g).at("visib_fract").get<double>() < 0.1) continue;  // BOP'19: at least 10 % visible
      PerObject& p = per[o.object_id];
      ++p.n;
      const int model = db.find(o.model);
      for (const recognize::Detection& d : r.detections) {
        if (d.model_index != model) continue;
        const auto c = frame.camera->project(d.T_scene_object.translation());
        const int bx = box[0], by = box[1], bw = box[2], bh = box[3];
        if (c && c->x() >= bx && c->x() < bx + bw && c->y() >= by && c->y() < by + bh) ++p.detected;
        const core::Mesh& mesh = db.objects[static_cast<std::size_t>(model)].mesh;
        if (mean_projection_error_px(mesh, d.T_scene_object, o.T_camera_object, *frame.camera) < 5) ++p.within_5px;
        const bool symmetric = o.object_id == 10 || o.object_id == 11;
        if (add_error_m(mesh, d.T_scene_object, o.T_camera_object, symmetric) < 0.1 * diameter[o.object_id]) {
          ++p.within_add;
        }
      }
    }
    std::printf("image %s: %zu detections, %.0f ms\n", frame.name.c_str(), r.detections.size(), times.back());
    std::fflush(stdout);
  }
  std::printf("\nLM-O scene 2, %d images, whole image, no depth\n", count);
  std::printf("%-12s %4s %9s %8s %8s\n", "object", "n", "detected", "5px", "ADD0.1d");
  PerObject all;
  double mean_add = 0;
  for (const int id : ids) {
    const PerObject& p = per[id];
    all.n += p.n, all.detected += p.detected, all.within_5px += p.within_5px, all.within_add += p.within_add;
    const double add_rate = p.n > 0 ? static_cast<double>(p.within_add) / p.n : 0;
    mean_add += add_rate / static_cast<double>(ids.size());
    std::printf("%-12s %4d %9.2f %8.2f %8.2f\n", names.at(id).c_str(), p.n, p.n ? 1.0 * p.detected / p.n : 0,
                p.n ? 1.0 * p.within_5px / p.n : 0, add_rate);
  }
  std::printf("%-12s %4d %9.2f %8.2f %8.2f (mean over objects %.2f)\n", "all", all.n, 1.0 * all.detected / all.n,
              1.0 * all.within_5px / all.n, 1.0 * all.within_add / all.n, mean_add);
  std::sort(times.begin(), times.end());
  std::printf("time per image (8 models): median %.0f ms; view generation %.0f ms in all, search %.0f ms in all\n",
              times[times.size() / 2], generation, search);
  return 0;
}
