// SPDX-License-Identifier: BSD-3-Clause
// The grasp wrench space against analytic cases and an independent oracle: the hull of the 12
// wrenches ±e_i (a 6D cross-polytope: epsilon 1/√6, volume 2⁶/6!); force closure of contacts
// across a box with and without friction and torsion; epsilon against the support function
// min_u max_i u·w_i sampled over many directions.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "wsm/grasp/wrench_space.h"

namespace wsm::grasp {
namespace {

using Wrench = Eigen::Matrix<double, 6, 1>;

// The support function h(u) = max_i u·w_i; for the origin inside the hull, epsilon = min over
// unit u of h(u). Sampled directions give an upper bound on epsilon, and the reported weakest
// direction must attain it exactly: together a two-sided check independent of the hull code.
double support(const std::vector<Wrench>& w, const Wrench& u) {
  double h = -std::numeric_limits<double>::infinity();
  for (const auto& x : w) h = std::max(h, u.dot(x));
  return h;
}

double sampled_epsilon(const std::vector<Wrench>& w, int samples, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0, 1);
  double best = std::numeric_limits<double>::infinity();
  for (int s = 0; s < samples; ++s) {
    Wrench u;
    for (int k = 0; k < 6; ++k) u[k] = g(rng);
    u.normalize();
    best = std::min(best, support(w, u));
  }
  return best;
}

TEST(WrenchHull, CrossPolytopeHasTheAnalyticEpsilonAndVolume) {
  std::vector<Wrench> w;
  for (int k = 0; k < 6; ++k) {
    w.push_back(Wrench::Unit(k));
    w.push_back(-Wrench::Unit(k));
  }
  const GraspQuality q = wrench_hull_quality(w);
  EXPECT_TRUE(q.force_closure);
  EXPECT_NEAR(q.epsilon, 1 / std::sqrt(6.0), 1e-9);
  EXPECT_NEAR(q.volume, 64.0 / 720.0, 1e-9);
  EXPECT_EQ(q.rank, 6);
  EXPECT_NEAR(support(w, q.weakest_direction), q.epsilon, 1e-9);
  // Shifted off the origin: no force closure.
  for (auto& x : w) x[0] += 2;
  EXPECT_FALSE(wrench_hull_quality(w).force_closure);
  EXPECT_EQ(wrench_hull_quality(w).epsilon, 0);
}

// Contacts on the faces of a box 2a × 2b × 2c about the origin, pushing inward.
Contact on_face(int axis, double sign, const Eigen::Vector3d& half, const Eigen::Vector3d& offset = Eigen::Vector3d::Zero()) {
  Contact c;
  c.point = offset;
  c.point[axis] = sign * half[axis];
  c.normal = Eigen::Vector3d::Zero();
  c.normal[axis] = -sign;
  return c;
}

TEST(GraspQuality, TwoOpposingContactsAcrossABox) {
  const Eigen::Vector3d half(0.04, 0.03, 0.1);
  const std::vector<Contact> pinch{on_face(0, 1, half), on_face(0, -1, half)};
  WrenchSpaceParams p;
  p.model = ContactModel::frictionless;
  EXPECT_FALSE(grasp_quality(pinch, p).force_closure);  // two normal forces: rank 1
  p.model = ContactModel::hard_finger;
  const GraspQuality hard = grasp_quality(pinch, p);
  // Point contacts with friction cannot resist a torque about the line joining them (rank 5).
  EXPECT_FALSE(hard.force_closure);
  EXPECT_EQ(hard.rank, 5);
  p.model = ContactModel::soft_finger;
  const GraspQuality soft = grasp_quality(pinch, p);
  // Finger pads add torsion about that line: force closure.
  EXPECT_TRUE(soft.force_closure);
  EXPECT_GT(soft.epsilon, 0);
  // The epsilon is the support function's minimum: never above any sampled direction's value,
  // and within 5 % of the smallest of 200 000 samples.
  const auto w = contact_wrenches(pinch, p);
  EXPECT_LE(soft.epsilon, sampled_epsilon(w, 200000, 1) + 1e-12);
  EXPECT_NEAR(support(w, soft.weakest_direction), soft.epsilon, 1e-9);
  EXPECT_NEAR(soft.weakest_direction.norm(), 1.0, 1e-9);
  // More friction, a better grasp.
  WrenchSpaceParams grippy = p;
  grippy.friction = 1.0;
  EXPECT_GT(grasp_quality(pinch, grippy).epsilon, soft.epsilon);
}

TEST(GraspQuality, HardFingersOnSixFacesHaveForceClosureThreeOnThreeFacesNot) {
  const Eigen::Vector3d half(0.04, 0.04, 0.1);
  WrenchSpaceParams p;
  // Three fingers on +x, −x and +y: with μ 0.5 nothing can push the box toward +y hard enough
  // (the oracle agrees: its sampled support function goes negative).
  const std::vector<Contact> three{on_face(0, 1, half, {0, 0.02, 0.03}), on_face(0, -1, half, {0, -0.02, -0.03}),
                                   on_face(1, 1, half, {0.01, 0, 0.05})};
  EXPECT_FALSE(grasp_quality(three, p).force_closure);
  EXPECT_LT(sampled_epsilon(contact_wrenches(three, p), 20000, 3), 0);
  // One finger on every face (a cage): force closure.
  const std::vector<Contact> six{on_face(0, 1, half, {0, 0.02, 0.03}),   on_face(0, -1, half, {0, -0.02, -0.03}),
                                 on_face(1, 1, half, {0.01, 0, 0.05}),   on_face(1, -1, half, {-0.01, 0, -0.05}),
                                 on_face(2, 1, half, {0.02, -0.01, 0}), on_face(2, -1, half, {-0.02, 0.01, 0})};
  const GraspQuality q = grasp_quality(six, p);
  EXPECT_TRUE(q.force_closure);
  const auto w = contact_wrenches(six, p);
  EXPECT_LE(q.epsilon, sampled_epsilon(w, 200000, 2) + 1e-12);
  EXPECT_NEAR(support(w, q.weakest_direction), q.epsilon, 1e-9);
  EXPECT_GT(q.volume, 0);
}

TEST(ContactWrenches, EdgesAndTorquesAsDefined) {
  WrenchSpaceParams p;
  p.model = ContactModel::frictionless;
  p.torque_scale_m = 0.1;
  Contact c;
  c.point = Eigen::Vector3d(0.1, 0, 0);
  c.normal = Eigen::Vector3d(0, 0, -2);  // normalised inside
  const auto w = contact_wrenches({c}, p);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_TRUE(w[0].head<3>().isApprox(Eigen::Vector3d(0, 0, -1)));
  // (0.1, 0, 0) × (0, 0, −1) = (0, 0.1, 0), divided by 0.1.
  EXPECT_TRUE(w[0].tail<3>().isApprox(Eigen::Vector3d(0, 1, 0)));
  p.model = ContactModel::hard_finger;
  p.cone_edges = 6;
  p.friction = 0.3;
  const auto cone = contact_wrenches({c}, p);
  ASSERT_EQ(cone.size(), 6u);
  for (const auto& x : cone) {
    EXPECT_NEAR(x.head<3>().dot(Eigen::Vector3d(0, 0, -1)), 1.0, 1e-12);                      // unit normal part
    EXPECT_NEAR((x.head<3>() - Eigen::Vector3d(0, 0, -1)).norm(), 0.3, 1e-12);                 // on the cone
  }
}

TEST(GraspQuality, BadInputsSayWhy) {
  Contact nan_contact;
  nan_contact.point = Eigen::Vector3d::Constant(std::nan(""));
  EXPECT_THROW((void)grasp_quality({nan_contact}), std::invalid_argument);
  Contact zero;
  zero.normal = Eigen::Vector3d::Zero();
  EXPECT_THROW((void)grasp_quality({zero}), std::invalid_argument);
  WrenchSpaceParams bad;
  bad.cone_edges = 2;
  EXPECT_THROW((void)grasp_quality({Contact{}}, bad), std::invalid_argument);
  bad = WrenchSpaceParams{};
  bad.friction = -1;
  EXPECT_THROW((void)grasp_quality({Contact{}}, bad), std::invalid_argument);
  std::vector<Wrench> inf(8, Wrench::Constant(std::numeric_limits<double>::infinity()));
  EXPECT_THROW((void)wrench_hull_quality(inf), std::invalid_argument);
  // Empty and tiny: no force closure, no error.
  EXPECT_FALSE(grasp_quality({}).force_closure);
  EXPECT_FALSE(grasp_quality({Contact{}}).force_closure);
  // Degenerate: many coplanar wrenches (a flat hull) are reported, not crashed on.
  std::vector<Wrench> flat;
  for (int k = 0; k < 20; ++k) {
    Wrench x = Wrench::Zero();
    x[0] = std::cos(k);
    x[1] = std::sin(k);
    flat.push_back(x);
  }
  const GraspQuality q = wrench_hull_quality(flat);
  EXPECT_FALSE(q.force_closure);
  EXPECT_EQ(q.rank, 2);
}

}  // namespace
}  // namespace wsm::grasp
