// SPDX-License-Identifier: BSD-3-Clause
// Primitive fits against known shapes: points sampled uniformly on the surface of a box, a
// cylinder and a sphere of known size and pose, with 1 mm of Gaussian noise, must give back the
// shape within 2 mm (issue 13), and the right type must come first.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <random>

#include "wsm/grasp/primitives.h"

namespace wsm::grasp {
namespace {

core::Pose some_pose() {
  core::Pose T = core::Pose::Identity();
  T.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.3, -0.5, 0.8).normalized()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(0.4, -0.2, 0.8);
  return T;
}

// Uniform on the box's surface (faces chosen by area).
std::vector<Eigen::Vector3d> box_points(const Eigen::Vector3d& size, const core::Pose& T, int n, double sigma,
                                        std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  std::normal_distribution<double> noise(0, sigma);
  const double areas[3] = {size.y() * size.z(), size.x() * size.z(), size.x() * size.y()};
  std::discrete_distribution<int> face({areas[0], areas[0], areas[1], areas[1], areas[2], areas[2]});
  std::vector<Eigen::Vector3d> pts;
  for (int k = 0; k < n; ++k) {
    const int f = face(rng);
    Eigen::Vector3d q(u(rng) * size.x(), u(rng) * size.y(), u(rng) * size.z());
    q[f / 2] = (f % 2 == 0 ? 0.5 : -0.5) * size[f / 2];
    pts.push_back(T * q + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
  }
  return pts;
}

std::vector<Eigen::Vector3d> cylinder_points(double r, double h, const core::Pose& T, int n, double sigma,
                                             std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> noise(0, sigma);
  const double side = 2 * M_PI * r * h, cap = M_PI * r * r;
  std::vector<Eigen::Vector3d> pts;
  for (int k = 0; k < n; ++k) {
    const double a = 2 * M_PI * u(rng);
    Eigen::Vector3d q;
    if (u(rng) * (side + 2 * cap) < side) {
      q = Eigen::Vector3d(r * std::cos(a), r * std::sin(a), (u(rng) - 0.5) * h);
    } else {
      const double rr = r * std::sqrt(u(rng));
      q = Eigen::Vector3d(rr * std::cos(a), rr * std::sin(a), (u(rng) < 0.5 ? -0.5 : 0.5) * h);
    }
    pts.push_back(T * q + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
  }
  return pts;
}

std::vector<Eigen::Vector3d> sphere_points(double r, const Eigen::Vector3d& c, int n, double sigma, std::mt19937_64& rng) {
  std::normal_distribution<double> g(0, 1), noise(0, sigma);
  std::vector<Eigen::Vector3d> pts;
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector3d d = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
    pts.push_back(c + r * d + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
  }
  return pts;
}

// Box sizes match up to the order and the sign of the axes: compare each true edge with the
// fitted edge along the same direction.
void expect_box(const Primitive& box, const Eigen::Vector3d& size, const core::Pose& T, double tol) {
  EXPECT_EQ(box.type, PrimitiveType::box);
  EXPECT_LT((box.T_frame_primitive.translation() - T.translation()).norm(), tol);
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d dir = T.linear().col(k);
    int best = 0;
    for (int j = 1; j < 3; ++j) {
      if (std::abs(box.T_frame_primitive.linear().col(j).dot(dir)) >
          std::abs(box.T_frame_primitive.linear().col(best).dot(dir))) {
        best = j;
      }
    }
    EXPECT_NEAR(box.size[best], size[k], tol) << "edge " << k;
    EXPECT_GT(std::abs(box.T_frame_primitive.linear().col(best).dot(dir)), std::cos(1.0 * M_PI / 180)) << "edge " << k;
  }
}

TEST(FitBox, RecoversAKnownBoxWithinTwoMillimetres) {
  std::mt19937_64 rng(1);
  const Eigen::Vector3d size(0.16, 0.06, 0.21);  // a cracker box
  const auto pts = box_points(size, some_pose(), 6000, 0.001, rng);
  const Primitive box = fit_box(pts);
  expect_box(box, size, some_pose(), 0.002);
  EXPECT_NEAR(box.rms_m, 0.001, 0.0005);  // the noise
}

TEST(FitBox, ACubeWhosePrincipalAxesAreArbitrary) {
  std::mt19937_64 rng(2);
  const Eigen::Vector3d size(0.1, 0.1, 0.1);
  const auto pts = box_points(size, some_pose(), 6000, 0.001, rng);
  expect_box(fit_box(pts), size, some_pose(), 0.002);
}

TEST(FitCylinder, RecoversAKnownCylinderWithinTwoMillimetres) {
  std::mt19937_64 rng(3);
  const double r = 0.034, h = 0.10;  // a soup can
  const auto pts = cylinder_points(r, h, some_pose(), 6000, 0.001, rng);
  const Primitive c = fit_cylinder(pts);
  EXPECT_EQ(c.type, PrimitiveType::cylinder);
  EXPECT_NEAR(c.size.x(), 2 * r, 0.002);
  EXPECT_NEAR(c.size.z(), h, 0.002);
  EXPECT_LT((c.T_frame_primitive.translation() - some_pose().translation()).norm(), 0.002);
  EXPECT_GT(std::abs(c.T_frame_primitive.linear().col(2).dot(some_pose().linear().col(2))), std::cos(1.0 * M_PI / 180));
  EXPECT_NEAR(c.rms_m, 0.001, 0.0005);
}

TEST(FitSphere, RecoversAKnownSphere) {
  std::mt19937_64 rng(4);
  const auto pts = sphere_points(0.05, Eigen::Vector3d(0.1, 0.2, 0.3), 3000, 0.001, rng);
  const Primitive s = fit_sphere(pts);
  EXPECT_NEAR(s.size.x(), 0.1, 0.001);
  EXPECT_LT((s.T_frame_primitive.translation() - Eigen::Vector3d(0.1, 0.2, 0.3)).norm(), 0.001);
}

TEST(FitPrimitives, TheTrueShapeComesFirst) {
  std::mt19937_64 rng(5);
  EXPECT_EQ(fit_primitives(box_points({0.16, 0.06, 0.21}, some_pose(), 4000, 0.001, rng)).front().type,
            PrimitiveType::box);
  EXPECT_EQ(fit_primitives(cylinder_points(0.034, 0.1, some_pose(), 4000, 0.001, rng)).front().type,
            PrimitiveType::cylinder);
  EXPECT_EQ(fit_primitives(sphere_points(0.05, Eigen::Vector3d::Zero(), 3000, 0.001, rng)).front().type,
            PrimitiveType::sphere);
}

TEST(SurfaceDistance, AnalyticCases) {
  Primitive box;
  box.size = Eigen::Vector3d(0.2, 0.1, 0.4);
  EXPECT_NEAR(surface_distance(box, Eigen::Vector3d(0.3, 0, 0)), 0.2, 1e-12);       // outside a face
  EXPECT_NEAR(surface_distance(box, Eigen::Vector3d(0, 0, 0)), 0.05, 1e-12);        // centre: nearest face
  EXPECT_NEAR(surface_distance(box, Eigen::Vector3d(0.2, 0.1, 0)), std::hypot(0.1, 0.05), 1e-12);  // past an edge
  Primitive cyl;
  cyl.type = PrimitiveType::cylinder;
  cyl.size = Eigen::Vector3d(0.1, 0.1, 0.2);
  EXPECT_NEAR(surface_distance(cyl, Eigen::Vector3d(0.08, 0, 0)), 0.03, 1e-12);
  EXPECT_NEAR(surface_distance(cyl, Eigen::Vector3d(0, 0, 0.15)), 0.05, 1e-12);
}

TEST(FitPrimitives, BadInputsSayWhy) {
  std::vector<Eigen::Vector3d> few(5, Eigen::Vector3d(0.1, 0.2, 0.3));
  EXPECT_THROW((void)fit_box(few), std::invalid_argument);
  EXPECT_THROW((void)fit_box({}), std::invalid_argument);
  std::vector<Eigen::Vector3d> line;
  for (int k = 0; k < 50; ++k) line.emplace_back(0.01 * k, 0, 0);
  EXPECT_THROW((void)fit_box(line), std::invalid_argument);
  EXPECT_THROW((void)fit_cylinder(line), std::invalid_argument);
  EXPECT_THROW((void)fit_sphere(line), std::invalid_argument);
  std::vector<Eigen::Vector3d> nan(100, Eigen::Vector3d::Constant(std::nan("")));
  EXPECT_THROW((void)fit_primitives(nan), std::invalid_argument);
  std::mt19937_64 rng(6);
  auto mixed = box_points({0.1, 0.2, 0.3}, core::Pose::Identity(), 2000, 0.0005, rng);
  mixed.push_back(Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()));
  mixed.push_back(Eigen::Vector3d::Constant(std::nan("")));
  const Primitive box = fit_box(mixed);  // non-finite points are skipped
  EXPECT_EQ(box.points, 2000u);
  PrimitiveFitParams bad;
  bad.surface_band_m = 0;
  EXPECT_THROW((void)fit_box(mixed, bad), std::invalid_argument);
  // A flat square (a plane, no volume): a box of zero thickness.
  std::vector<Eigen::Vector3d> plane;
  for (int i = 0; i < 20; ++i) {
    for (int j = 0; j < 20; ++j) plane.emplace_back(0.01 * i, 0.01 * j, 0);
  }
  const Primitive flat = fit_box(plane);
  EXPECT_NEAR(flat.size.minCoeff(), 0.0, 1e-9);
}

}  // namespace
}  // namespace wsm::grasp
