// SPDX-License-Identifier: BSD-3-Clause
// The object database: building an entry against the renderer's geometry, the on-disk format's
// round trip, and malformed files.
#include <gtest/gtest.h>

#include <fstream>

#include "support/test_support.h"
#include "wsm/core/mesh_primitives.h"
#include "wsm/io/file_access.h"
#include "wsm/io/file_error.h"
#include "wsm/recognize/object_database.h"
#include "wsm/sim/objects.h"

namespace wsm::recognize {
namespace {

const sim::ObjectModel& cereal_box() { return sim::known_catalog().front(); }

TEST(ObjectDatabase, FeaturesLieOnTheModelSurface) {
  const sim::ObjectModel& m = cereal_box();
  const ObjectEntry e = build_object_entry(m.name, m.mesh, {.views = 24});
  ASSERT_GT(e.features.size(), 300U);
  e.features.check_consistent("test");
  EXPECT_NEAR(e.height_m, m.height_m, 1e-6);
  // The box is axis-aligned, standing on z = 0: every feature lies on one of its faces.
  const core::Bounds3 b = m.mesh.bounds();
  int on_surface = 0;
  for (const auto& k : e.features.keypoints) {
    const Eigen::Vector3d p = k.position.cast<double>();
    const Eigen::Vector3d lo = p - b.min, hi = b.max - p;
    const double face = std::min(lo.minCoeff(), hi.minCoeff());
    if (std::fabs(face) < 0.004) ++on_surface;
    if (k.normal.allFinite()) {
      EXPECT_NEAR(k.normal.norm(), 1.0, 1e-3);
    }
  }
  EXPECT_GT(on_surface, static_cast<int>(e.features.size() * 95 / 100));
  // Seed 000 Fig. 11: the box (about 19 x 7 cm) is reachable across its narrow side only.
  ASSERT_FALSE(e.access.empty());
  // Its planned grasps (seed 002 §IV-C) close across the 7 cm side, all in force closure.
  ASSERT_FALSE(e.grasps.empty());
  for (const Grasp& g : e.grasps) {
    EXPECT_LE(g.width_m, 0.085 + 1e-9);
    EXPECT_TRUE(g.force_closure);
    EXPECT_GT(g.epsilon, 0);
  }
}

TEST(ObjectDatabase, RoundTrip) {
  test::ScratchDir dir;
  ObjectDatabase db;
  db.objects.push_back(build_object_entry("box", cereal_box().mesh, {.views = 8}));
  db.objects.push_back(build_object_entry("plain", core::make_box({0.1, 0.1, 0.1}), {.views = 4}));
  ASSERT_FALSE(db.objects[0].grasps.empty());
  Grasp& planned = db.objects[0].grasps[0];  // as the grasp planner fills it
  planned.epsilon = 0.031;
  planned.volume = 2.5e-5;
  planned.force_closure = true;
  planned.preshape = "pinch-box-face";
  save_database(dir.path(), db);
  const ObjectDatabase back = load_database(dir.path());
  ASSERT_EQ(back.objects.size(), 2U);
  for (std::size_t i = 0; i < 2; ++i) {
    const ObjectEntry &a = db.objects[i], &b = back.objects[i];
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.features.descriptors, b.features.descriptors);
    ASSERT_EQ(a.features.size(), b.features.size());
    for (std::size_t k = 0; k < a.features.size(); ++k) {
      EXPECT_EQ(a.features.keypoints[k].position, b.features.keypoints[k].position);
    }
    EXPECT_EQ(a.feature_views, b.feature_views);
    EXPECT_EQ(a.mesh.triangles.size(), b.mesh.triangles.size());
    EXPECT_EQ(a.mesh.has_texture(), b.mesh.has_texture());
    EXPECT_EQ(a.access.size(), b.access.size());
    ASSERT_EQ(a.grasps.size(), b.grasps.size());
    for (std::size_t g = 0; g < a.grasps.size(); ++g) {
      EXPECT_TRUE(a.grasps[g].T_object_gripper.isApprox(b.grasps[g].T_object_gripper, 1e-12));
      EXPECT_EQ(a.grasps[g].width_m, b.grasps[g].width_m);
      EXPECT_EQ(a.grasps[g].quality, b.grasps[g].quality);
      EXPECT_EQ(a.grasps[g].epsilon, b.grasps[g].epsilon);
      EXPECT_EQ(a.grasps[g].volume, b.grasps[g].volume);
      EXPECT_EQ(a.grasps[g].force_closure, b.grasps[g].force_closure);
      EXPECT_EQ(a.grasps[g].preshape, b.grasps[g].preshape);
    }
  }
  EXPECT_EQ(back.find("plain"), 1);
  EXPECT_EQ(back.find("nothing"), -1);
}

TEST(ObjectDatabase, UntexturedModelHasNoFeatures) {
  // A plain grey box: SIFT finds almost nothing to learn (a few shading corners), and an entry
  // is made, not an error; a printed box of the same views has hundreds.
  const ObjectEntry e = build_object_entry("plain", core::make_box({0.1, 0.1, 0.1}), {.views = 6});
  EXPECT_LT(e.features.size(), 40U);
}

TEST(ObjectDatabase, MalformedFilesAreFileErrors) {
  test::ScratchDir dir;
  EXPECT_THROW(load_database(dir.path()), io::FileError);  // no database.json
  ObjectDatabase db;
  db.objects.push_back(build_object_entry("box", cereal_box().mesh, {.views = 4}));
  save_database(dir.path(), db);
  const auto bin = dir.path() / "box" / "features.bin";
  const std::string good = io::read_file(bin);
  auto expect_bad = [&](const std::string& content, const char* what) {
    io::write_file_atomic(bin, content);
    EXPECT_THROW(load_database(dir.path()), io::FileError) << what;
  };
  expect_bad(good.substr(0, good.size() - 1), "truncated");
  expect_bad("XXXX" + good.substr(4), "bad magic");
  std::string v2 = good;
  v2[4] = 2;
  expect_bad(v2, "newer version");
  expect_bad("", "empty");
  io::write_file_atomic(bin, good);
  EXPECT_NO_THROW(load_database(dir.path()));
  io::write_file_atomic(dir.path() / "database.json", "{\"format\": \"wsm-object-database\", \"version\": 99, \"objects\": []}");
  EXPECT_THROW(load_database(dir.path()), io::FileError);
  io::write_file_atomic(dir.path() / "database.json", "not json");
  EXPECT_THROW(load_database(dir.path()), io::FileError);
  io::write_file_atomic(dir.path() / "database.json", "{\"format\": \"wsm-object-database\", \"version\": 1, \"objects\": [\"../x\"]}");
  EXPECT_THROW(load_database(dir.path()), io::FileError);
  io::write_file_atomic(dir.path() / "database.json",
                        "{\"format\": \"wsm-object-database\", \"version\": 1, \"objects\": [\"box\", \"box\"]}");
  EXPECT_THROW(load_database(dir.path()), io::FileError);  // listed twice
  io::write_file_atomic(dir.path() / "database.json", "{\"format\": \"wsm-object-database\", \"version\": 1, \"objects\": [\"box\"]}");
  EXPECT_NO_THROW(load_database(dir.path()));
  // object.json naming a file outside the object's folder, or a fractional feature count.
  const std::string object = io::read_file(dir.path() / "box" / "object.json");
  auto with = [&](const std::string& from, const std::string& to) {
    std::string o = object;
    const auto at = o.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) o.replace(at, from.size(), to);
    io::write_file_atomic(dir.path() / "box" / "object.json", o);
  };
  with("\"mesh.ply\"", "\"../box/mesh.ply\"");
  EXPECT_THROW(load_database(dir.path()), io::FileError);
  with("\"count\": ", "\"count\": 0.5, \"was\": ");
  EXPECT_THROW(load_database(dir.path()), io::FileError);
}

TEST(ObjectDatabase, BadArguments) {
  EXPECT_THROW(build_object_entry("x", core::Mesh{}), std::invalid_argument);
  EXPECT_THROW(build_object_entry("x", cereal_box().mesh, {.views = 0}), std::invalid_argument);
  EXPECT_THROW(build_object_entry("x", cereal_box().mesh, {.distances_m = {-1.0}}), std::invalid_argument);
  test::ScratchDir dir;
  ObjectDatabase db;
  db.objects.resize(2);
  db.objects[0].name = db.objects[1].name = "same";
  db.objects[0].mesh = db.objects[1].mesh = core::make_box({0.1, 0.1, 0.1});
  EXPECT_THROW(save_database(dir.path(), db), std::invalid_argument);
  db.objects[1].name = "a/b";
  EXPECT_THROW(save_database(dir.path(), db), std::invalid_argument);
}

}  // namespace
}  // namespace wsm::recognize
