// SPDX-License-Identifier: BSD-3-Clause
// The simulator against its own ground truth in independent ways: planes from back-projected
// depth, silhouettes from each object rendered alone, noise statistics against the model.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "support/test_support.h"
#include "wsm/core/depth_to_cloud.h"
#include "wsm/core/mesh_primitives.h"
#include "wsm/io/dataset.h"
#include "wsm/io/file_access.h"
#include "wsm/io/ply.h"
#include "wsm/sim/scene.h"
#include "wsm/sim/scene_writer.h"
#include "wsm/sim/sensors.h"

namespace wsm::sim {
namespace {

const core::PinholeCamera kCam{525, 525, 319.5, 239.5, 640, 480, 0.1, 10.0};

SensorParams noise_free() {
  SensorParams p;
  p.noise = false;
  return p;
}

core::Pose view_of(const Scene& s) {
  const Eigen::Vector3d t = s.target().T_world_object.translation();
  return views_around(t, 1, 0.8, 0.9, 0, t - Eigen::Vector3d(0, 1, 0)).front();
}

TEST(SimScene, ObjectsStandOnTheTableWithoutOverlap) {
  for (std::uint64_t seed : {1u, 2u, 3u, 4u}) {
    const Scene s = generate_scene({.seed = seed, .known_objects = 4, .clutter_objects = 4});
    ASSERT_EQ(s.objects.size(), 8u);
    int targets = 0;
    for (std::size_t i = 0; i < s.objects.size(); ++i) {
      const auto& o = s.objects[i];
      targets += o.target ? 1 : 0;
      const Eigen::Vector3d p = o.T_world_object.translation();
      EXPECT_NEAR(p.z(), s.table_height_m, 1e-12);  // standing on the top
      const double r = s.models[i].footprint_radius_m;
      EXPECT_LE(std::abs(p.x()) + r, s.table_size_m.x() / 2);
      EXPECT_LE(std::abs(p.y()) + r, s.table_size_m.y() / 2);
      for (std::size_t j = 0; j < i; ++j) {
        const double d = (p - s.objects[j].T_world_object.translation()).head<2>().norm();
        EXPECT_GE(d, r + s.models[j].footprint_radius_m) << "seed " << seed << " objects " << i << ", " << j;
      }
      // Every vertex is above the table top: no object sinks into it.
      for (const auto& v : s.models[i].mesh.vertices) EXPECT_GE(v.z(), -1e-6f);
    }
    EXPECT_EQ(targets, 1);
    EXPECT_TRUE(s.target().known);
  }
}

TEST(SimScene, SameSeedSameSceneOtherSeedOtherScene) {
  const Scene a = generate_scene({.seed = 11});
  const Scene b = generate_scene({.seed = 11});
  const Scene c = generate_scene({.seed = 12});
  ASSERT_EQ(a.objects.size(), b.objects.size());
  for (std::size_t i = 0; i < a.objects.size(); ++i) {
    EXPECT_TRUE(a.objects[i].T_world_object.isApprox(b.objects[i].T_world_object, 0));
    EXPECT_EQ(a.models[i].mesh.texture.data, b.models[i].mesh.texture.data);
  }
  EXPECT_FALSE(a.objects[0].T_world_object.isApprox(c.objects[0].T_world_object, 1e-6));
}

TEST(SimScene, TexturelessCatalogIsTheKnownCatalogUnprinted) {
  const auto& printed = known_catalog();
  const auto& plain = textureless_catalog();
  ASSERT_EQ(plain.size(), printed.size());
  ASSERT_EQ(plain.size(), static_cast<std::size_t>(kCatalogSize));
  std::vector<core::Rgb8> colours;
  for (std::size_t i = 0; i < plain.size(); ++i) {
    const core::Mesh& m = plain[i].mesh;
    EXPECT_EQ(plain[i].name, printed[i].name);  // the same object, so the same name
    EXPECT_TRUE(plain[i].known);
    EXPECT_EQ(m.vertices, printed[i].mesh.vertices);
    EXPECT_EQ(m.triangles, printed[i].mesh.triangles);
    EXPECT_DOUBLE_EQ(plain[i].footprint_radius_m, printed[i].footprint_radius_m);
    EXPECT_DOUBLE_EQ(plain[i].height_m, printed[i].height_m);
    EXPECT_TRUE(printed[i].mesh.has_texture());
    EXPECT_TRUE(m.texture.empty()) << plain[i].name;
    EXPECT_TRUE(m.uvs.empty()) << plain[i].name;
    ASSERT_EQ(m.colors.size(), m.vertices.size()) << plain[i].name;
    for (const core::Rgb8& c : m.colors) ASSERT_EQ(c, m.colors.front()) << plain[i].name;  // uniform
    const core::Rgb8 c = m.colors.front();
    EXPECT_GE(std::min({c.r, c.g, c.b}), 180) << plain[i].name << ": a light colour";
    EXPECT_EQ(std::count(colours.begin(), colours.end(), c), 0) << plain[i].name << ": one colour per entry";
    colours.push_back(c);
  }
  EXPECT_EQ(&textureless_catalog(), &plain);  // built once
}

TEST(SimScene, TexturelessSceneHasTheTexturedScenesPlacement) {
  // Same seed, textured and not: the same models in the same places, only the known objects'
  // appearance differs (clutter keeps its plain texture).
  const Scene a = generate_scene({.seed = 3, .known_objects = 4, .clutter_objects = 2});
  const Scene b = generate_scene({.seed = 3, .known_objects = 4, .clutter_objects = 2, .textureless = true});
  EXPECT_FALSE(a.textureless);
  EXPECT_TRUE(b.textureless);
  ASSERT_EQ(a.objects.size(), 6u);
  ASSERT_EQ(b.objects.size(), a.objects.size());
  for (std::size_t i = 0; i < a.objects.size(); ++i) {
    EXPECT_EQ(b.objects[i].model, a.objects[i].model);
    EXPECT_EQ(b.objects[i].known, a.objects[i].known);
    EXPECT_EQ(b.objects[i].target, a.objects[i].target);
    EXPECT_TRUE(b.objects[i].T_world_object.isApprox(a.objects[i].T_world_object, 0)) << i;
    EXPECT_EQ(b.models[i].mesh.vertices, a.models[i].mesh.vertices) << i;
    if (a.objects[i].known) {
      EXPECT_TRUE(a.models[i].mesh.has_texture());
      EXPECT_FALSE(b.models[i].mesh.has_texture());
      EXPECT_TRUE(b.models[i].mesh.uvs.empty());
      ASSERT_TRUE(b.models[i].mesh.has_colors());
      const core::Rgb8 c = b.models[i].mesh.colors.front();
      EXPECT_EQ(std::count(b.models[i].mesh.colors.begin(), b.models[i].mesh.colors.end(), c),
                static_cast<std::ptrdiff_t>(b.models[i].mesh.vertices.size()));
    } else {
      EXPECT_EQ(b.models[i].mesh.texture.data, a.models[i].mesh.texture.data) << i;
    }
  }
}

// The colour variance of the pixels labelled `label`, as the variance of their chromaticity
// (r, g, b) / (r + g + b) summed over the three: Lambertian shading multiplies R, G and B by one
// factor, which the chromaticity divides out, so a plain albedo leaves only 8-bit quantization
// (pixels brighter than r + g + b = 90: ≤ 0.5/90 ≈ 0.006 per channel, variance ≲ 1e-4), while a
// print of random colour patches (channels in 40 … 240) varies by ~0.1 per channel.
struct MaskColour {
  double chroma_variance = 0;
  std::size_t pixels = 0;
};
MaskColour mask_colour(const SensorFrame& f, std::uint32_t label) {
  double sum[3] = {0, 0, 0}, sum2[3] = {0, 0, 0};
  std::size_t bright = 0;
  MaskColour m;
  for (int v = 0; v < f.labels.height; ++v) {
    for (int u = 0; u < f.labels.width; ++u) {
      if (f.labels.at(u, v) != label) continue;
      ++m.pixels;
      double rgb[3], total = 0;
      for (int c = 0; c < 3; ++c) total += rgb[c] = static_cast<double>(f.color.at(u, v, c));
      if (total < 90) continue;  // too dark: the chromaticity is mostly quantization
      ++bright;
      for (int c = 0; c < 3; ++c) {
        sum[c] += rgb[c] / total;
        sum2[c] += rgb[c] / total * (rgb[c] / total);
      }
    }
  }
  if (bright == 0) return m;
  const auto n = static_cast<double>(bright);
  for (int c = 0; c < 3; ++c) m.chroma_variance += sum2[c] / n - (sum[c] / n) * (sum[c] / n);
  return m;
}

TEST(SimSensors, TexturelessObjectsLookPlain) {
  // The same view of the textured and the textureless scene of one seed: the same silhouettes
  // (same geometry), and inside each known object's mask the colour changes only in brightness
  // (shading 0.25 + 0.75 |cos|), not in hue as across the print's patches. (The raw RGB variance
  // does not show it: a white cylinder shaded from 245 down to 61 varies more than a dark print.)
  const SceneParams params{.seed = 3, .known_objects = 3, .clutter_objects = 2};
  SceneParams plain_params = params;
  plain_params.textureless = true;
  const Scene a = generate_scene(params), b = generate_scene(plain_params);
  render::Renderer ra, rb;
  SceneRenderer sa(ra, a), sb(rb, b);
  Random rng_a(1), rng_b(1);
  const SensorFrame fa = simulate_view(sa, kCam, view_of(a), noise_free(), rng_a);
  const SensorFrame fb = simulate_view(sb, kCam, view_of(b), noise_free(), rng_b);
  EXPECT_TRUE(fb.T_world_camera.isApprox(fa.T_world_camera, 0));
  EXPECT_EQ(fb.labels.data, fa.labels.data);
  int seen = 0;
  for (const SceneObject& o : a.objects) {
    if (!o.known) continue;
    const MaskColour ca = mask_colour(fa, o.label()), cb = mask_colour(fb, o.label());
    ASSERT_EQ(ca.pixels, cb.pixels);
    if (ca.pixels < 500) continue;  // hardly seen: no statistics
    ++seen;
    EXPECT_GT(ca.chroma_variance, 0.01) << o.model << " (" << ca.pixels << " pixels)";
    EXPECT_LT(cb.chroma_variance, 1e-4) << o.model << " (" << cb.pixels << " pixels)";
  }
  EXPECT_GE(seen, 2);  // of the three known objects, two are well in view
}

TEST(SimScene, BadParametersAndTooManyObjects) {
  EXPECT_THROW(generate_scene({.known_objects = -1}), std::invalid_argument);
  EXPECT_THROW(generate_scene({.table_size_m = {0.1, 0.1}}), std::invalid_argument);
  EXPECT_THROW_WITH(generate_scene({.known_objects = 60, .clutter_objects = 0}), std::runtime_error, "does not fit");
  EXPECT_THROW(views_around({0, 0, 0}, 0, 1, 0, 0, {1, 0, 0}), std::invalid_argument);
  Random rng(1);
  EXPECT_THROW(make_can_object("c", -0.03, 0.1, true, rng), std::invalid_argument);
  EXPECT_THROW(make_mug_object("m", 0.04, std::nan(""), true, rng), std::invalid_argument);
  EXPECT_THROW(make_blob_object("b", 0, rng), std::invalid_argument);
}

TEST(SimSceneData, RealCadModelsPopulateScenes) {
  WSM_REQUIRE_DATA(ycb, "ycb_meshes_untextured/005_tomato_soup_can_textured.obj");
  WSM_REQUIRE_DATA(lmo, "bop_lmo_scene2/models_eval/obj_000005.ply");
  SceneParams p;
  p.seed = 3;
  p.known_objects = 1;
  p.clutter_objects = 1;
  p.model_files = {{ycb, 1.0, true}, {lmo, 0.001, true}};
  const Scene s = generate_scene(p);
  ASSERT_EQ(s.objects.size(), 4u);
  EXPECT_TRUE(s.objects[0].target);
  // The YCB soup can is 10.2 cm tall, the LM-O watering can (obj 5) 19.4 cm (models_info).
  EXPECT_NEAR(s.models[0].height_m, 0.102, 0.005);
  EXPECT_NEAR(s.models[1].height_m, 0.1937, 0.002);
  render::Renderer r;
  SceneRenderer sr(r, s);
  Random rng(1);
  const SensorFrame f = simulate_view(sr, kCam, view_of(s), noise_free(), rng);
  EXPECT_GT(std::count(f.labels.data.begin(), f.labels.data.end(), s.objects[0].label()), 500);
}

TEST(SimViews, CamerasLookAtTheTarget) {
  const Eigen::Vector3d t(0.1, -0.05, 0.8);
  const auto poses = views_around(t, 5, 0.7, 0.8, 2.0, t - Eigen::Vector3d(0, 1, 0));
  ASSERT_EQ(poses.size(), 5u);
  for (const auto& T : poses) {
    EXPECT_TRUE(core::is_rigid(T, 1e-9));
    const Eigen::Vector3d in_camera = T.inverse() * t;
    EXPECT_NEAR(in_camera.x(), 0, 1e-9);  // on the optical axis
    EXPECT_NEAR(in_camera.y(), 0, 1e-9);
    EXPECT_NEAR(in_camera.z(), 0.7, 1e-9);
    EXPECT_LT((T.linear() * Eigen::Vector3d::UnitY()).z(), 0);  // image down is world down
  }
}

TEST(SimSensors, NoiseFreeDepthLiesOnTheGroundTruthPlanes) {
  const Scene s = generate_scene({.seed = 5});
  render::Renderer r;
  SceneRenderer sr(r, s);
  Random rng(1);
  const SensorFrame f = simulate_view(sr, kCam, view_of(s), noise_free(), rng);
  const core::Cloud cloud = core::cloud_from_depth(f.depth, kCam);
  std::size_t table = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (!cloud.is_finite(i)) continue;
    const Eigen::Vector3d p_world = f.T_world_camera * cloud.positions[i].cast<double>();
    const std::uint32_t label = f.labels.data[i];
    if (label == kTableLabel && std::abs(s.table_plane.signed_distance(p_world)) < 0.01) ++table;
    if (label == kFloorLabel) {
      EXPECT_NEAR(s.floor_plane.signed_distance(p_world), 0, 2e-3);
    }
    if (label == kWallLabel) {
      EXPECT_NEAR(s.wall_plane.signed_distance(p_world), 0, 2e-3);
    }
  }
  // Most table pixels are on its top (the rest on its edges and legs).
  EXPECT_GT(table, 50000u);
}

TEST(SimSensors, LabelsAreTheSilhouettesOfTheGroundTruthPoses) {
  // Each object rendered alone at its ground-truth pose covers every pixel labelled with it; the
  // pixels of its solo silhouette that carry another label are exactly those where the scene
  // surface is nearer (an occluder).
  const Scene s = generate_scene({.seed = 9});
  render::Renderer r;
  SceneRenderer sr(r, s);
  Random rng(1);
  const SensorFrame f = simulate_view(sr, kCam, view_of(s), noise_free(), rng);
  render::Renderer solo;
  for (std::size_t i = 0; i < s.objects.size(); ++i) {
    const render::Instance inst{solo.add_mesh(s.models[i].mesh), s.objects[i].T_world_object, 1};
    const render::RenderResult alone = solo.render(render::View{kCam, f.T_world_camera}, {&inst, 1});
    std::size_t labelled = 0;
    for (std::size_t p = 0; p < f.labels.data.size(); ++p) {
      const bool in_silhouette = alone.labels.data[p] == 1;
      const bool labelled_here = f.labels.data[p] == s.objects[i].label();
      labelled += labelled_here ? 1 : 0;
      if (labelled_here) {
        ASSERT_TRUE(in_silhouette) << "object " << i << " pixel " << p;
      }
      if (in_silhouette && !labelled_here) {
        ASSERT_LT(f.true_depth.data[p], alone.depth.data[p]) << "object " << i;
      }
    }
  }
}

TEST(SimSensors, RgbdNoiseOnAPlaneMatchesTheModel) {
  // A fronto-parallel plane at 1.5 m: the model's axial σ is 1.2 mm + 1.9 mm/m² · 1.1² m² =
  // 3.50 mm; disparity quantization adds steps of z²·(1/8)/(f·b) = 7.14 mm, i.e. a uniform error
  // of σ = 7.14/√12 = 2.06 mm, for 4.06 mm in all. The mean stays at 1.5 m.
  core::ImageF32 depth(640, 480, 1, 1.5f);
  Random rng(42);
  const core::ImageF32 noisy = apply_rgbd_noise(depth, kCam, RgbdNoise{}, rng);
  double sum = 0, sum2 = 0;
  std::size_t n = 0;
  for (float z : noisy.data) {
    if (!std::isfinite(z)) continue;
    sum += z;
    sum2 += double(z) * z;
    ++n;
  }
  EXPECT_EQ(n, 640u * 480u);  // no grazing angles, no edges: nothing missing
  const double count = static_cast<double>(n);
  const double mean = sum / count, sd = std::sqrt(sum2 / count - mean * mean);
  EXPECT_NEAR(mean, 1.5, 5e-4);
  EXPECT_NEAR(sd, 0.00406, 0.1 * 0.00406);
}

TEST(SimSensors, RgbdDropsGrazingAnglesAndShadows) {
  // A plane seen at 80 degrees from its normal is beyond the 75-degree limit: all missing.
  const Eigen::Matrix3d R = Eigen::AngleAxisd(80 * std::numbers::pi / 180, Eigen::Vector3d::UnitY()).toRotationMatrix();
  render::Renderer r;
  render::Instance plane{r.add_mesh(core::make_rectangle(0.5, 0.5)), core::Pose::Identity(), 1};
  plane.T_world_object.linear() = R;
  plane.T_world_object.translation() = Eigen::Vector3d(0, 0, 1);
  const render::RenderResult seen = r.render(render::View{kCam, core::Pose::Identity()}, {&plane, 1});
  Random rng(3);
  const core::ImageF32 noisy = apply_rgbd_noise(seen.depth, kCam, RgbdNoise{}, rng);
  std::size_t rendered = 0, kept = 0;
  for (std::size_t i = 0; i < noisy.data.size(); ++i) {
    rendered += std::isfinite(seen.depth.data[i]) ? 1 : 0;
    kept += std::isfinite(noisy.data[i]) ? 1 : 0;
  }
  EXPECT_GT(rendered, 1000u);
  EXPECT_LT(kept, rendered / 50);
  // A step from 1 m to 2 m: the shadow band right of the edge is f·b·(1/1 − 1/2) = 19.7 → 20 px.
  core::ImageF32 step(640, 480, 1, 2.0f);
  for (int v = 0; v < 480; ++v) for (int u = 0; u < 320; ++u) step.at(u, v) = 1.0f;
  const core::ImageF32 shadowed = apply_rgbd_noise(step, kCam, RgbdNoise{}, rng);
  for (int u = 320; u < 340; ++u) EXPECT_TRUE(std::isnan(shadowed.at(u, 240))) << u;
  EXPECT_TRUE(std::isfinite(shadowed.at(341, 240)));
  EXPECT_TRUE(std::isfinite(shadowed.at(319, 240)));
}

TEST(SimSensors, TofFlyingPixelsLieBetweenTheSurfaces) {
  core::ImageF32 step(64, 8, 1, 2.0f);
  for (int v = 0; v < 8; ++v) for (int u = 0; u < 32; ++u) step.at(u, v) = 1.0f;
  Random rng(5);
  const core::ImageF32 t = apply_tof_noise(step, {.sigma_m = 0, .sigma_per_m = 0}, rng);
  // Columns 31 and 32 see both surfaces: mixed depths strictly between 1 and 2 m (almost surely).
  int flying = 0;
  for (int v = 0; v < 8; ++v) {
    for (int u : {31, 32}) flying += (t.at(u, v) > 1.0f && t.at(u, v) < 2.0f) ? 1 : 0;
    EXPECT_FLOAT_EQ(t.at(10, v), 1.0f);
    EXPECT_FLOAT_EQ(t.at(50, v), 2.0f);
  }
  EXPECT_EQ(flying, 16);
}

TEST(SimOutput, SameSeedGivesByteIdenticalFiles) {
  test::ScratchDir a, b;
  for (const auto* dir : {&a, &b}) {
    const Scene s = generate_scene({.seed = 21, .known_objects = 2, .clutter_objects = 1});
    render::Renderer r;
    SceneRenderer sr(r, s);
    Random rng(21);
    std::vector<SensorFrame> frames;
    const auto poses = views_around(s.target().T_world_object.translation(), 2, 0.8, 0.9, 1.0, {0, -1, 0});
    for (const auto& T : poses) frames.push_back(simulate_view(sr, kCam, T, {}, rng));
    write_sim_output(dir->path(), s, frames, {});
  }
  std::size_t files = 0;
  for (const auto& e : std::filesystem::recursive_directory_iterator(a.path())) {
    if (!e.is_regular_file()) continue;
    const auto rel = std::filesystem::relative(e.path(), a.path());
    EXPECT_EQ(io::read_file(e.path()), io::read_file(b.path() / rel)) << rel;
    ++files;
  }
  EXPECT_GT(files, 10u);
  EXPECT_TRUE(std::filesystem::exists(a / "view_01/depth.png"));
}

TEST(SimOutput, WrittenViewsReadBackWithTheirGroundTruth) {
  test::ScratchDir dir;
  const Scene s = generate_scene({.seed = 4, .known_objects = 2, .clutter_objects = 2});
  render::Renderer r;
  SceneRenderer sr(r, s);
  Random rng(4);
  std::vector<SensorFrame> frames;
  for (const auto& T : views_around(s.target().T_world_object.translation(), 2, 0.8, 0.9, 1.0, {0, -1, 0})) {
    frames.push_back(simulate_view(sr, kCam, T, {}, rng));
  }
  write_sim_output(dir.path(), s, frames, {});
  const auto ds = io::open_dataset(dir.path());
  EXPECT_EQ(ds->kind(), io::DatasetKind::wsm_sim);
  ASSERT_EQ(ds->size(), 2u);
  const io::Frame f = ds->read(1);
  ASSERT_TRUE(f.T_world_camera);
  EXPECT_TRUE(f.T_world_camera->isApprox(frames[1].T_world_camera, 1e-12));
  ASSERT_EQ(f.objects.size(), s.objects.size());
  for (std::size_t i = 0; i < s.objects.size(); ++i) {
    const core::Pose expected = frames[1].T_world_camera.inverse() * s.objects[i].T_world_object;
    EXPECT_LT(core::translation_error_m(f.objects[i].T_camera_object, expected), 1e-9);
  }
  // depth.png holds millimetres: within half a millimetre of the simulated depth.
  for (std::size_t p = 0; p < f.depth.data.size(); p += 97) {
    const float z = frames[1].depth.data[p];
    if (std::isfinite(z)) {
      EXPECT_NEAR(f.depth.data[p], z, 5.01e-4f);
    } else {
      EXPECT_TRUE(std::isnan(f.depth.data[p]));
    }
  }
}

TEST(SimOutput, TexturelessSceneReadsBackWithItsColours) {
  // The PLY files carry the plain vertex colours (no UVs, no texture PNG named or written);
  // scene.json records the flag. Clutter keeps its texture.
  test::ScratchDir dir;
  const Scene s = generate_scene({.seed = 6, .known_objects = 2, .clutter_objects = 1, .textureless = true});
  render::Renderer r;
  SceneRenderer sr(r, s);
  Random rng(6);
  write_sim_output(dir.path(), s, {simulate_view(sr, kCam, view_of(s), {}, rng)}, {});
  const std::string json = io::read_file(dir / "scene.json");
  EXPECT_NE(json.find("\"textureless\": true"), std::string::npos);
  for (std::size_t i = 0; i < s.objects.size(); ++i) {
    const std::string name = s.models[i].name;
    const core::Mesh m = io::read_ply_mesh(dir / "models" / (name + ".ply"));
    EXPECT_EQ(m.vertices.size(), s.models[i].mesh.vertices.size()) << name;
    const bool png = std::filesystem::exists(dir / "models" / (name + ".png"));
    EXPECT_EQ(json.find("\"models/" + name + ".png\"") != std::string::npos, png) << name;
    if (s.objects[i].known) {
      EXPECT_FALSE(png) << name;
      EXPECT_TRUE(m.uvs.empty()) << name;
      EXPECT_EQ(m.colors, s.models[i].mesh.colors) << name;
    } else {
      EXPECT_TRUE(png) << name;
    }
  }
  const auto ds = io::open_dataset(dir.path());
  ASSERT_EQ(ds->size(), 1u);
  EXPECT_EQ(ds->read(0).objects.size(), s.objects.size());
}

TEST(SimOutput, StereoViewsHaveTwoImagesAndACalibration) {
  test::ScratchDir dir;
  const Scene s = generate_scene({.seed = 8, .known_objects = 1, .clutter_objects = 0});
  render::Renderer r;
  SceneRenderer sr(r, s);
  Random rng(8);
  SensorParams stereo;
  stereo.kind = SensorKind::stereo;
  const SensorFrame f = simulate_view(sr, kCam, view_of(s), stereo, rng);
  EXPECT_TRUE(f.depth.empty());
  ASSERT_EQ(f.right.width, 640);
  EXPECT_NE(f.right.data, f.color.data);
  write_sim_output(dir.path(), s, {f}, stereo);
  EXPECT_TRUE(std::filesystem::exists(dir / "view_00/left.png"));
  EXPECT_TRUE(std::filesystem::exists(dir / "view_00/right.png"));
  EXPECT_NE(io::read_file(dir / "view_00/stereo.json").find("\"baseline_m\": 0.12"), std::string::npos);
}

}  // namespace
}  // namespace wsm::sim
