// SPDX-License-Identifier: BSD-3-Clause
// The view search space of seed 003 §IV-B.1 against analytic truth: the spherical view
// parameters round trip, synthetic boxes standing on the plane z = 0 seen from known views
// (their footprint centre's view must lie in the ranges, every point in the RoI), clipping and
// the not-ok outcomes, bad inputs, and the circular ranges' containment and merging.
#include <cmath>
#include <numbers>
#include <vector>

#include "support/test_support.h"
#include "wsm/segment/table_scene.h"
#include "wsm/segment/view_search_space.h"

namespace wsm::segment {
namespace {

constexpr double kPi = std::numbers::pi;
const core::PinholeCamera kCam{525, 525, 319.5, 239.5, 640, 480, 0.1, 10.0};
const core::Plane kFloor = core::Plane::from_point_normal({0, 0, 0}, {0, 0, 1});

double angle_diff(double a, double b) { return std::remainder(a - b, 2 * kPi); }

core::Pose rotation(double angle_rad, const Eigen::Vector3d& axis) {
  core::Pose T = core::Pose::Identity();
  T.linear() = Eigen::AngleAxisd(angle_rad, axis).toRotationMatrix();
  return T;
}

ViewRange point_range(const ViewParams& v) {
  return {.lon_min_rad = v.lon_rad,
          .lon_max_rad = v.lon_rad,
          .lat_min_rad = v.lat_rad,
          .lat_max_rad = v.lat_rad,
          .roll_min_rad = v.roll_rad,
          .roll_max_rad = v.roll_rad,
          .r_min_m = v.r_m,
          .r_max_m = v.r_m};
}

// Rotations compared by ‖R_a − R_b‖ (≈ √2 × the angle): rotation_error_rad's acos resolves only
// ~2e-8 rad.
testing::AssertionResult poses_near(const core::Pose& a, const core::Pose& b, double tol) {
  const double rotation = (a.linear() - b.linear()).norm(), shift = core::translation_error_m(a, b);
  if (rotation <= tol && shift <= tol) return testing::AssertionSuccess();
  return testing::AssertionFailure()
         << "rotation difference " << rotation << ", translation error " << shift << " m\n"
         << a.matrix() << "\nvs\n"
         << b.matrix();
}

TEST(ViewSearchSpaceViews, RoundTripOnAGrid) {
  for (const double lon : {-kPi, -2.0, -0.5, 0.0, 1.0, 3.0}) {
    for (const double lat : {-kPi / 2, -1.2, -0.3, 0.0, 0.7, 1.4, kPi / 2}) {
      for (const double roll : {-3.0, -1.0, 0.0, 0.5, 2.5}) {
        for (const double r : {0.3, 1.5}) {
          SCOPED_TRACE(testing::Message()
                       << "lon " << lon << " lat " << lat << " roll " << roll << " r " << r);
          const core::Pose T = camera_from_view(lon, lat, roll, r);
          ASSERT_TRUE(core::is_rigid(T, 1e-12));
          EXPECT_NEAR(T.translation().norm(), r, 1e-12);
          // The optical axis points from the camera at the origin.
          EXPECT_NEAR(T.linear().col(2).dot(-T.translation().normalized()), 1.0, 1e-12);
          const ViewParams v = view_from_camera(T);
          EXPECT_GE(v.lon_rad, -kPi);
          EXPECT_LT(v.lon_rad, kPi);
          EXPECT_NEAR(v.lat_rad, lat, 1e-9);
          EXPECT_NEAR(v.r_m, r, 1e-12);
          EXPECT_TRUE(
              poses_near(camera_from_view(v.lon_rad, v.lat_rad, v.roll_rad, v.r_m), T, 1e-9));
          if (std::abs(lat) < kPi / 2) {
            EXPECT_NEAR(angle_diff(v.lon_rad, lon), 0, 1e-9);
            EXPECT_NEAR(angle_diff(v.roll_rad, roll), 0, 1e-9);
            // Object +z in the image points along (−sin γ, −cos γ): γ = 0 is image up.
            const Eigen::Vector3d up = T.linear().transpose() * Eigen::Vector3d::UnitZ();
            const Eigen::Vector2d dir = up.head<2>().normalized();
            EXPECT_NEAR(dir.x(), -std::sin(roll), 1e-9);
            EXPECT_NEAR(dir.y(), -std::cos(roll), 1e-9);
          }
        }
      }
    }
  }
}

TEST(ViewSearchSpaceViews, PolesAreWellDefined) {
  // At β = 90° the camera is on +z looking down, its image up along the meridian's limit
  // (−cos α, −sin α, 0): the pose is the limit of β → 90°.
  const core::Pose top = camera_from_view(0.6, kPi / 2, 0.0, 2.0);
  EXPECT_TRUE(top.translation().isApprox(Eigen::Vector3d(0, 0, 2), 1e-12));
  EXPECT_TRUE(top.linear().col(2).isApprox(Eigen::Vector3d(0, 0, -1), 1e-12));
  EXPECT_TRUE(
      top.linear().col(1).isApprox(Eigen::Vector3d(std::cos(0.6), std::sin(0.6), 0), 1e-12));
  EXPECT_TRUE(poses_near(camera_from_view(0.6, kPi / 2 - 1e-7, 0.0, 2.0), top, 1e-6));
  // A camera exactly above (no horizontal offset): α = 0 and the roll that gives its pose back.
  for (const double height : {2.0, -2.0}) {
    const core::Pose above = core::look_at({0, 0, height}, {0, 0, 0});
    const ViewParams v = view_from_camera(above);
    EXPECT_EQ(v.lon_rad, 0.0);
    EXPECT_NEAR(v.lat_rad, std::copysign(kPi / 2, height), 1e-15);
    EXPECT_NEAR(v.r_m, 2.0, 1e-15);
    EXPECT_TRUE(
        poses_near(camera_from_view(v.lon_rad, v.lat_rad, v.roll_rad, v.r_m), above, 1e-12));
  }
}

TEST(ViewSearchSpaceViews, CameraOffTheOriginKeepsItsRoll) {
  const core::Pose T = camera_from_view(0.8, 0.4, 0.3, 1.0);
  // Panned about its y or tilted about its x axis: the smallest rotation back is the inverse.
  for (const core::Pose& turned : {core::Pose(T * rotation(0.2, Eigen::Vector3d::UnitY())),
                                   core::Pose(T * rotation(-0.15, Eigen::Vector3d::UnitX()))}) {
    const ViewParams v = view_from_camera(turned);
    EXPECT_NEAR(v.lon_rad, 0.8, 1e-12);
    EXPECT_NEAR(v.lat_rad, 0.4, 1e-12);
    EXPECT_NEAR(v.roll_rad, 0.3, 1e-12);
    EXPECT_NEAR(v.r_m, 1.0, 1e-12);
  }
  EXPECT_NEAR(view_from_camera(T * rotation(0.2, Eigen::Vector3d::UnitZ())).roll_rad, 0.5, 1e-12);
}

TEST(ViewSearchSpaceViews, BadInputsThrow) {
  EXPECT_THROW_WITH(static_cast<void>(camera_from_view(0, 0, 0, 0)), std::invalid_argument,
                    "r_m=0 must be");
  EXPECT_THROW_WITH(static_cast<void>(camera_from_view(0, 2, 0, 1)), std::invalid_argument,
                    "lat_rad=2");
  EXPECT_THROW_WITH(static_cast<void>(camera_from_view(NAN, 0, 0, 1)), std::invalid_argument,
                    "must be finite");
  EXPECT_THROW_WITH(static_cast<void>(view_from_camera(core::Pose::Identity())),
                    std::invalid_argument, "at the object origin");
  core::Pose skew = core::Pose::Identity();
  skew.linear()(0, 1) = 0.5;
  EXPECT_THROW_WITH(static_cast<void>(view_from_camera(skew)), std::invalid_argument, "rigid");
}

// A box 2a × 2b × h standing on the plane z = 0 at `centre` turned by `yaw`, its side and top
// faces sampled every 5 mm, described as segment_table_scene does. The object frame is the box's
// bottom centre with the box's axes.
struct StandingBox {
  core::Cloud cloud;
  ObjectCluster cluster;
  core::Pose T_world_object;
};

StandingBox standing_box(const Eigen::Vector2d& centre, double yaw, const Eigen::Vector3d& size) {
  StandingBox s;
  s.T_world_object = rotation(yaw, Eigen::Vector3d::UnitZ());
  s.T_world_object.translation() << centre, 0;
  const double step = 0.005;
  const auto nx = static_cast<int>(std::lround(size.x() / step)),
             ny = static_cast<int>(std::lround(size.y() / step));
  const auto nz = static_cast<int>(std::lround(size.z() / step));
  for (int i = 0; i <= nx; ++i) {
    for (int j = 0; j <= ny; ++j) {
      for (int k = 0; k <= nz; ++k) {
        if (i != 0 && i != nx && j != 0 && j != ny && k != nz) continue;  // inside or bottom
        const Eigen::Vector3d local(i * step - size.x() / 2, j * step - size.y() / 2, k * step);
        s.cloud.positions.push_back((s.T_world_object * local).cast<float>());
      }
    }
  }
  s.cloud.width = s.cloud.positions.size();
  std::vector<std::uint32_t> all(s.cloud.size());
  for (std::uint32_t i = 0; i < all.size(); ++i) all[i] = i;
  s.cluster = describe_cluster(s.cloud, all, kFloor);
  return s;
}

const Eigen::Vector3d kSize(0.08, 0.06, 0.2);
const double kHalfDiagonal = std::hypot(0.04, 0.03);  // of the footprint

testing::AssertionResult roi_holds_points(const Roi& roi, const core::Cloud& cloud,
                                          const core::Pose& T_camera_world) {
  if (roi.x < 0 || roi.y < 0 || roi.x + roi.width > kCam.width ||
      roi.y + roi.height > kCam.height) {
    return testing::AssertionFailure() << "roi " << roi.x << "," << roi.y << " " << roi.width << "x"
                                       << roi.height << " leaves the image";
  }
  for (const Eigen::Vector3f& p : cloud.positions) {
    const auto uv = kCam.project(T_camera_world * p.cast<double>());
    if (!uv || !kCam.contains(*uv)) continue;
    if (uv->x() < roi.x - 0.5 || uv->x() >= roi.x + roi.width - 0.5 || uv->y() < roi.y - 0.5 ||
        uv->y() >= roi.y + roi.height - 0.5) {
      return testing::AssertionFailure() << "pixel " << uv->transpose() << " outside roi " << roi.x
                                         << "," << roi.y << " " << roi.width << "x" << roi.height;
    }
  }
  return testing::AssertionSuccess();
}

TEST(ViewSearchSpace, SyntheticBoxSeenFromKnownViews) {
  const StandingBox s = standing_box({0.1, -0.05}, 0.3, kSize);
  const ViewSearchParams params{};
  const double tilt = params.tilt_tolerance_rad, margin = params.position_margin_m;
  for (const double lon : {-2.5, 0.7, 2.0}) {
    for (const double lat : {0.2, 0.6, 1.0}) {
      for (const double roll : {-0.3, 0.0, 0.4}) {
        SCOPED_TRACE(testing::Message() << "lon " << lon << " lat " << lat << " roll " << roll);
        const double r = 1.2;
        const ViewParams truth{.lon_rad = lon, .lat_rad = lat, .roll_rad = roll, .r_m = r};
        const core::Pose T_camera_world =
            (s.T_world_object * camera_from_view(lon, lat, roll, r)).inverse();
        const ViewSearchSpace space = view_search_space(s.cluster, kFloor, T_camera_world, kCam);
        ASSERT_EQ(space.status, core::StatusCode::ok);
        EXPECT_TRUE(space.views.valid());
        EXPECT_TRUE(space.views.contains(point_range(truth)));
        EXPECT_DOUBLE_EQ(space.views.lon_max_rad - space.views.lon_min_rad,
                         2 * kPi);  // the yaw is free
        // The footprint centre is a candidate: its view ± tilt, ± margin are inside.
        EXPECT_LE(space.views.lat_min_rad, lat - tilt + 1e-9);
        EXPECT_GE(space.views.lat_max_rad, lat + tilt - 1e-9);
        // ±5 cm at 1.2 m change β by at most ~0.05 / 1.2 rad.
        EXPECT_LT(space.views.lat_max_rad - space.views.lat_min_rad,
                  2 * tilt + 2 * kHalfDiagonal / r);
        EXPECT_TRUE(space.views.contains(point_range({lon, lat, roll - tilt, r})));
        EXPECT_TRUE(space.views.contains(point_range({lon, lat, roll + tilt, r})));
        // Far from the pole the roll is narrow: the tilt widened by 1 / cos β both ways, plus the
        // spread over the footprint (a few degrees).
        const double widen = std::asin(std::sin(tilt) / std::cos(space.views.lat_max_rad));
        EXPECT_LT(space.views.roll_max_rad - space.views.roll_min_rad, 2 * widen + 0.1);
        // r is to the origin, on the footprint: within its half diagonal of r, plus the margins.
        EXPECT_LE(space.views.r_min_m, r - margin + 1e-9);
        EXPECT_GE(space.views.r_max_m, r + margin - 1e-9);
        EXPECT_LE(space.views.r_max_m - space.views.r_min_m, 2 * kHalfDiagonal + 2 * margin + 1e-3);
        EXPECT_TRUE(roi_holds_points(space.roi, s.cloud, T_camera_world));
        // The centre of the box, h/2 above the footprint centre.
        const Eigen::Vector3d centre =
            T_camera_world * (s.T_world_object * Eigen::Vector3d(0, 0, 0.1));
        EXPECT_LT((space.centre_camera - centre).norm(), 2e-3);
      }
    }
  }
}

TEST(ViewSearchSpace, CovarianceIsTheBoxPropagated) {
  const StandingBox s = standing_box({0, 0}, 0.0, kSize);
  const core::Pose T_camera_world = camera_from_view(0.4, 0.5, 0.1, 1.0).inverse();
  const ViewSearchParams params{};
  const ViewSearchSpace space = view_search_space(s.cluster, kFloor, T_camera_world, kCam, params);
  const Eigen::Matrix<double, 6, 6>& cov = space.covariance;
  EXPECT_TRUE(cov.isApprox(cov.transpose(), 1e-12));
  EXPECT_TRUE((cov.topRightCorner<3, 3>().isZero(0)));
  // The trace is invariant under the rotation: Σ (half extent + margin)².
  const Eigen::Vector3d h = s.cluster.obb.half_extents_m;
  EXPECT_NEAR((cov.topLeftCorner<3, 3>().trace()),
              (h.array() + params.position_margin_m).square().sum(), 1e-12);
  // Vertical variance (h_z + margin)² along the table normal, seen in the camera frame.
  const Eigen::Vector3d n = T_camera_world.linear() * Eigen::Vector3d::UnitZ();
  EXPECT_NEAR(n.dot(cov.topLeftCorner<3, 3>() * n), std::pow(0.1 + params.position_margin_m, 2),
              1e-6);
  const Eigen::Vector3d horizontal = T_camera_world.linear() * Eigen::Vector3d::UnitX();
  const Eigen::Matrix3d rot = cov.bottomRightCorner<3, 3>();
  EXPECT_NEAR(n.dot(rot * n), kPi * kPi, 1e-12);
  EXPECT_NEAR(horizontal.dot(rot * horizontal),
              params.tilt_tolerance_rad * params.tilt_tolerance_rad, 1e-12);
  // Not upright: every rotation free, latitude and roll full; r still to a point of the box.
  const ViewSearchSpace free =
      view_search_space(s.cluster, kFloor, T_camera_world, kCam, {.upright = false});
  EXPECT_TRUE((
      free.covariance.bottomRightCorner<3, 3>().isApprox(kPi * kPi * Eigen::Matrix3d::Identity())));
  EXPECT_EQ(free.views.lat_min_rad, -kPi / 2);
  EXPECT_EQ(free.views.lat_max_rad, kPi / 2);
  EXPECT_EQ(free.views.roll_max_rad - free.views.roll_min_rad, 2 * kPi);
  EXPECT_TRUE(free.views.contains(point_range({0.4, 0.5, 0.1, 1.0})));
  EXPECT_TRUE(free.views.contains(space.views));
}

TEST(ViewSearchSpace, NearlyOverheadCameraHasAFullRoll) {
  // β = 86°: the normal tilted by 5° may point anywhere around the view axis.
  const StandingBox s = standing_box({0, 0}, 0.0, kSize);
  const core::Pose T_camera_world = camera_from_view(0.0, 1.5, 0.0, 1.0).inverse();
  const ViewSearchSpace space = view_search_space(s.cluster, kFloor, T_camera_world, kCam);
  ASSERT_EQ(space.status, core::StatusCode::ok);
  EXPECT_EQ(space.views.roll_max_rad - space.views.roll_min_rad, 2 * kPi);
  EXPECT_EQ(space.views.lat_max_rad, kPi / 2);
  EXPECT_TRUE(roi_holds_points(space.roi, s.cloud, T_camera_world));
}

TEST(ViewSearchSpace, BorderOutsideAndBehind) {
  const StandingBox s = standing_box({0, 0}, 0.0, kSize);
  const core::Pose T_world_camera = camera_from_view(0.3, 0.5, 0.0, 1.2);
  // Panned about its y axis by θ, the camera sees the origin at u = cx − fx·tan θ = 5.
  const double theta = std::atan((kCam.cx - 5) / kCam.fx);
  const core::Pose T_border =
      (T_world_camera * rotation(theta, Eigen::Vector3d::UnitY())).inverse();
  const ViewSearchSpace border = view_search_space(s.cluster, kFloor, T_border, kCam);
  ASSERT_EQ(border.status, core::StatusCode::ok);
  EXPECT_EQ(border.roi.x, 0);
  EXPECT_GT(border.roi.width, 0);
  EXPECT_TRUE(roi_holds_points(border.roi, s.cloud, T_border));
  EXPECT_TRUE(border.views.contains(point_range({0.3, 0.5, 0.0, 1.2})));
  // Panned by 1 rad (the half field of view is 31°, the box 7° wide): outside; by π: behind.
  for (const double pan : {1.0, kPi}) {
    const core::Pose T = (T_world_camera * rotation(pan, Eigen::Vector3d::UnitY())).inverse();
    const ViewSearchSpace away = view_search_space(s.cluster, kFloor, T, kCam);
    EXPECT_EQ(away.status, core::StatusCode::not_found);
    EXPECT_TRUE(away.roi.empty());
  }
}

TEST(ViewSearchSpace, BoxAcrossTheNearPlaneIsClipped) {
  // Cloud frame = camera frame; the table y = 0.1 (normal −y, up in the image); a 20 cm box
  // standing on it from z = −0.05 to 0.15: its part beyond the near plane (0.1 m) fills the image,
  // and the camera above the footprint makes the roll free.
  ObjectCluster cluster;
  cluster.obb.T_cloud_box.linear().col(0) = Eigen::Vector3d::UnitX();
  cluster.obb.T_cloud_box.linear().col(1) = Eigen::Vector3d::UnitZ();
  cluster.obb.T_cloud_box.linear().col(2) = -Eigen::Vector3d::UnitY();
  cluster.obb.T_cloud_box.translation() = Eigen::Vector3d(0, 0, 0.05);
  cluster.obb.half_extents_m = Eigen::Vector3d(0.1, 0.1, 0.1);
  const core::Plane table = core::Plane::from_point_normal({0, 0.1, 0}, {0, -1, 0});
  const ViewSearchSpace space = view_search_space(cluster, table, core::Pose::Identity(), kCam);
  ASSERT_EQ(space.status, core::StatusCode::ok);
  EXPECT_EQ(space.roi.x, 0);
  EXPECT_EQ(space.roi.y, 0);
  EXPECT_EQ(space.roi.width, kCam.width);
  EXPECT_EQ(space.roi.height, kCam.height);
  EXPECT_EQ(space.views.roll_max_rad - space.views.roll_min_rad, 2 * kPi);
  EXPECT_EQ(space.views.lat_max_rad, kPi / 2);
  EXPECT_DOUBLE_EQ(space.views.r_min_m, 0.1 - 0.01);  // straight down to the table, less the margin
}

TEST(ViewSearchSpace, BadInputsThrow) {
  const StandingBox s = standing_box({0, 0}, 0.0, kSize);
  const core::Pose T = camera_from_view(0.3, 0.5, 0.0, 1.2).inverse();
  core::Plane nan_table = kFloor;
  nan_table.offset = NAN;
  EXPECT_THROW_WITH(static_cast<void>(view_search_space(s.cluster, nan_table, T, kCam)),
                    std::invalid_argument, "[wsm::segment::view_search_space] table normal");
  nan_table = kFloor;
  nan_table.normal.x() = NAN;
  EXPECT_THROW_WITH(static_cast<void>(view_search_space(s.cluster, nan_table, T, kCam)),
                    std::invalid_argument, "table normal");
  EXPECT_THROW_WITH(
      static_cast<void>(view_search_space(s.cluster, kFloor, T, kCam, {.tilt_tolerance_rad = -1})),
      std::invalid_argument,
      "[wsm::segment::view_search_space] tilt_tolerance_rad=-1 must be >= 0");
  EXPECT_THROW_WITH(
      static_cast<void>(view_search_space(s.cluster, kFloor, T, kCam, {.position_margin_m = NAN})),
      std::invalid_argument, "position_margin_m=");
  EXPECT_THROW_WITH(
      static_cast<void>(view_search_space(s.cluster, kFloor, T, kCam, {.roi_margin_px = -2})),
      std::invalid_argument, "roi_margin_px=-2");
  EXPECT_THROW_WITH(
      static_cast<void>(view_search_space(s.cluster, kFloor, T, kCam, {.min_distance_m = -1})),
      std::invalid_argument, "min_distance_m=-1");
  core::PinholeCamera bad = kCam;
  bad.fx = 0;
  EXPECT_THROW_WITH(static_cast<void>(view_search_space(s.cluster, kFloor, T, bad)),
                    std::invalid_argument, "[wsm::segment::view_search_space] fx=0");
  ObjectCluster broken = s.cluster;
  broken.obb.half_extents_m.y() = INFINITY;
  EXPECT_THROW_WITH(static_cast<void>(view_search_space(broken, kFloor, T, kCam)),
                    std::invalid_argument, "cluster.obb");
  broken = s.cluster;
  broken.obb.T_cloud_box.translation().x() = NAN;
  EXPECT_THROW_WITH(static_cast<void>(view_search_space(broken, kFloor, T, kCam)),
                    std::invalid_argument, "cluster.obb");
  core::Pose not_rigid = T;
  not_rigid.linear() *= 2;
  EXPECT_THROW_WITH(static_cast<void>(view_search_space(s.cluster, kFloor, not_rigid, kCam)),
                    std::invalid_argument, "T_camera_cloud");
}

ViewRange range(double lon_lo, double lon_hi, double roll_lo = -0.2, double roll_hi = 0.2) {
  return {.lon_min_rad = lon_lo,
          .lon_max_rad = lon_hi,
          .lat_min_rad = -0.5,
          .lat_max_rad = 0.5,
          .roll_min_rad = roll_lo,
          .roll_max_rad = roll_hi,
          .r_min_m = 0.5,
          .r_max_m = 1.0};
}

TEST(ViewSearchSpaceRange, ContainsPlainRanges) {
  const ViewRange a = range(-1, 1);
  EXPECT_FALSE(ViewRange{}.valid());
  EXPECT_TRUE(a.valid());
  EXPECT_FALSE(a.contains(ViewRange{}));
  EXPECT_TRUE(a.contains(a));
  EXPECT_TRUE(a.contains(range(-0.5, 0.5, 0, 0.1)));
  EXPECT_FALSE(a.contains(range(-0.5, 1.2)));
  EXPECT_FALSE(a.contains(range(-0.5, 0.5, 0, 0.3)));
  ViewRange b = range(-0.5, 0.5);
  b.lat_max_rad = 0.5 + 1e-10;  // within the default tolerance
  EXPECT_TRUE(a.contains(b));
  b.lat_max_rad = 0.6;
  EXPECT_FALSE(a.contains(b));
  EXPECT_TRUE(a.contains(b, 0.2));
  b = range(-0.5, 0.5);
  b.r_min_m = 0.4;
  EXPECT_FALSE(a.contains(b));
  b.r_min_m = 0.6, b.r_max_m = 0.9;
  EXPECT_TRUE(a.contains(b));
}

TEST(ViewSearchSpaceRange, ContainsAcrossTheWrap) {
  const ViewRange w = range(3.0, 3.5);  // [3.0, π] ∪ [−π, 3.5 − 2π ≈ −2.78]
  EXPECT_TRUE(w.valid());
  EXPECT_TRUE(w.contains(range(-3.1, -3.0)));
  EXPECT_TRUE(w.contains(range(3.1, 3.2)));
  EXPECT_TRUE(w.contains(range(3.1, -3.0 + 2 * kPi)));
  EXPECT_FALSE(w.contains(range(-2.7, -2.6)));
  EXPECT_FALSE(w.contains(range(2.9, 3.1)));
  EXPECT_FALSE(w.contains(range(-1, 1)));
  const ViewRange full = range(-kPi, kPi);
  EXPECT_TRUE(full.contains(w));
  EXPECT_FALSE(w.contains(full));
  // Roll is circular too.
  EXPECT_TRUE(range(-1, 1, 3.0, 3.5).contains(range(-1, 1, -3.1, -3.0)));
  EXPECT_FALSE(range(-1, 1, 3.0, 3.5).contains(range(-1, 1, 0, 0.1)));
  EXPECT_FALSE(range(-1, 1 + 2 * kPi).valid());  // wider than the circle
  EXPECT_FALSE(range(3.5, 4.0).valid());         // starts past π
}

}  // namespace
}  // namespace wsm::segment
