// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Grasp quality in the grasp wrench space (seed 002 §IV-C: "'Largest sphere in grasp wrench
// space' is used as grasp quality measurement, so that the grasp can resist with independence of
// the perturbation direction"): the epsilon quality of Ferrari and Canny ("Planning optimal
// grasps", ICRA 1992) — the radius of the largest ball about the origin inside the convex hull
// of the contact wrenches, with unit total normal force (their Q1) — the hull's volume, and
// force closure (the origin strictly inside). The 6D hull is Qhull's (Barber et al. 1996).

#include <Eigen/Core>
#include <string_view>
#include <vector>

#include "wsm/grasp/export.h"

namespace wsm::grasp {

/// A contact on the object: where, and the direction the finger pushes (into the object).
struct Contact {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< unit, pointing into the object
};

enum class ContactModel {
  frictionless,  ///< normal force only
  hard_finger,   ///< point contact with Coulomb friction: a cone of forces, no torsion
  soft_finger,   ///< friction cone plus torsional friction about the normal (a finger pad)
};

[[nodiscard]] WSM_GRASP_EXPORT std::string_view to_string(ContactModel model);

struct WrenchSpaceParams {
  ContactModel model = ContactModel::hard_finger;
  double friction = 0.5;  ///< Coulomb coefficient μ
  int cone_edges = 8;     ///< the friction cone as a pyramid of this many edges (≥ 3)
  /// Soft finger: the largest torsion per unit normal force, metres (μ times the pad's
  /// effective radius; 0.5 × 1 cm by default).
  double torsion_per_force_m = 0.005;
  /// Torques are taken about this point (the object's centre of mass) and divided by
  /// `torque_scale_m` so that forces and torques are comparable (Ferrari and Canny use the
  /// object's largest distance from the centre; Miller's GraspIt! the same). 0: the largest
  /// distance of a contact from `center`.
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  double torque_scale_m = 0;
};

struct GraspQuality {
  bool force_closure = false;
  /// Radius of the largest ball about the origin inside the hull; 0 without force closure.
  double epsilon = 0;
  /// Volume of the hull (0 when the wrenches span fewer than 6 dimensions).
  double volume = 0;
  /// With force closure: the unit wrench direction the grasp resists least (the normal of the
  /// hull facet nearest the origin): a disturbance along it is the first to break the grasp.
  Eigen::Matrix<double, 6, 1> weakest_direction = Eigen::Matrix<double, 6, 1>::Zero();
  std::size_t wrenches = 0;
  int rank = 0;  ///< dimension the wrenches span (6 needed for force closure)
};

/// The wrenches of the contacts: per contact, the friction cone's edge forces with unit normal
/// component (and for soft fingers the torsion bounds), each (f, (p − c) × f / L).
/// Throws std::invalid_argument for non-finite contacts, zero normals or bad parameters.
[[nodiscard]] WSM_GRASP_EXPORT std::vector<Eigen::Matrix<double, 6, 1>> contact_wrenches(
    const std::vector<Contact>& contacts, const WrenchSpaceParams& params = {});

/// Epsilon, volume and force closure of a set of 6D wrenches (the hull of the wrenches and
/// the origin is not taken: only the wrenches' own hull). Throws std::invalid_argument for
/// non-finite wrenches.
[[nodiscard]] WSM_GRASP_EXPORT GraspQuality wrench_hull_quality(const std::vector<Eigen::Matrix<double, 6, 1>>& wrenches);

/// contact_wrenches, then wrench_hull_quality.
[[nodiscard]] WSM_GRASP_EXPORT GraspQuality grasp_quality(const std::vector<Contact>& contacts,
                                                          const WrenchSpaceParams& params = {});

}  // namespace wsm::grasp
