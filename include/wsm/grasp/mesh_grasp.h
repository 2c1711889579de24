// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Grasps simulated against an object's triangle mesh, the way GraspIt! plans them offline
// (seed 002 §IV-C): the hand, in a preshape, starts on an approach line generated from a shape
// primitive (approaches.h), moves along its approach until the palm or a finger first touches
// the mesh, backs off by a small standoff, closes each finger until its pad touches (or its
// travel ends), and the pads' contacts are scored by their wrench-space epsilon (wrench_space.h,
// soft-finger contacts). The object is assumed not to move while the fingers close (GraspIt!'s
// static object), so each finger stops at its own first contact.

#include <Eigen/Core>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "wsm/core/mesh.h"
#include "wsm/core/pose.h"
#include "wsm/grasp/approaches.h"
#include "wsm/grasp/export.h"
#include "wsm/grasp/hand.h"
#include "wsm/grasp/primitives.h"
#include "wsm/grasp/wrench_space.h"

namespace wsm::grasp {

namespace detail {
class TriangleBvh;
}

/// An object's mesh prepared for grasp simulation: its triangles in a bounding-volume
/// hierarchy, its centre (for the torques of the wrench space) and bounding sphere. Immutable
/// after construction; share one between threads and calls.
class WSM_GRASP_EXPORT MeshGraspTarget {
 public:
  /// Throws std::invalid_argument for an inconsistent mesh (non-finite vertex, index out of
  /// range) or one without a triangle of positive area.
  explicit MeshGraspTarget(const core::Mesh& mesh);

  /// The centre torques are taken about: the enclosed volume's centroid when the mesh encloses
  /// a positive volume whose centroid lies within its bounds (a closed, outward-wound mesh),
  /// else the centre of its bounding box. Object frame.
  [[nodiscard]] const Eigen::Vector3d& center() const { return center_; }
  /// The largest distance of a vertex from center(): the torque scale of Ferrari and Canny.
  [[nodiscard]] double torque_scale_m() const { return torque_scale_m_; }
  /// A sphere holding the whole mesh.
  [[nodiscard]] const Eigen::Vector3d& bounding_center() const { return bounding_center_; }
  [[nodiscard]] double bounding_radius_m() const { return bounding_radius_m_; }
  [[nodiscard]] const detail::TriangleBvh& bvh() const { return *bvh_; }

 private:
  std::shared_ptr<const detail::TriangleBvh> bvh_;
  Eigen::Vector3d center_ = Eigen::Vector3d::Zero();
  double torque_scale_m_ = 0;
  Eigen::Vector3d bounding_center_ = Eigen::Vector3d::Zero();
  double bounding_radius_m_ = 0;
};

enum class MeshGraspStatus {
  ok,                  ///< every finger touched the mesh
  no_contact,          ///< the approach passed the object without touching it
  collision_at_start,  ///< the hand intersected the mesh before moving
  fingers_missed,      ///< some finger closed to its travel limit without touching
};

[[nodiscard]] WSM_GRASP_EXPORT std::string_view to_string(MeshGraspStatus status);

struct MeshGraspParams {
  /// After the first touch of the approach the hand backs off this far before closing (so the
  /// fingers do not start in contact and the palm does not press on the object).
  double standoff_m = 0.002;
  /// The approach's longest travel from the start pose; 0: until the palm face has passed the
  /// object's bounding sphere (nothing can be touched after that).
  double max_approach_m = 0;
  /// The mesh within this distance of a pad at its touch forms the contact patch whose centroid
  /// is the contact point (a pad that yields this much).
  double contact_tolerance_m = 0.0005;
  int cone_edges = 8;  ///< friction-cone edges of the quality (wrench_space.h)

  // Planning (plan_mesh_grasps) only.
  ApproachParams approaches;  ///< approach lines from each primitive
  /// The hand's preshapes to try on every approach; empty: all of them.
  std::vector<std::string> preshapes;
  /// Two grasps of the same preshape whose hand poses differ by less than both of these are
  /// one (the better is kept).
  double duplicate_distance_m = 0.005;
  double duplicate_angle_rad = 0.1;
  int threads = 1;  ///< simulations run on this many threads (0: all); same result at any count
};

/// One simulated grasp.
struct MeshGrasp {
  MeshGraspStatus status = MeshGraspStatus::no_contact;
  std::string preshape;
  /// The approach it came from (plan_mesh_grasps; box_face for a direct simulate_grasp call).
  ApproachKind approach = ApproachKind::box_face;
  /// The hand at the grasp (after the standoff), object frame.
  core::Pose T_object_hand = core::Pose::Identity();
  /// The hand's axes with the origin at the contacts' centroid (for a parallel jaw the
  /// GraspCandidate convention: z approach, y closing, origin midway between the pads); the
  /// hand pose when there are no contacts.
  core::Pose T_object_grasp = core::Pose::Identity();
  double approach_travel_m = 0;   ///< from the start pose to T_object_hand
  std::string first_touch;        ///< "palm" or the finger's name that stopped the approach
  std::vector<double> closure_m;  ///< per finger: how far it closed (its travel if it missed)
  std::vector<Contact> contacts;  ///< one per finger that touched, inward normals
  std::vector<std::size_t> contact_finger;  ///< the finger of each contact
  GraspQuality quality;  ///< of the contacts (soft finger); zero when fewer than two
};

/// Simulates one grasp: the hand in `preshape`, fingers open, at T_object_hand_start, moving
/// along its +z. Throws std::invalid_argument for an invalid hand, an unknown preshape, a
/// non-rigid or non-finite start pose, or bad parameters. Thread-safe.
[[nodiscard]] WSM_GRASP_EXPORT MeshGrasp simulate_grasp(const MeshGraspTarget& target,
                                                        const Hand& hand, std::string_view preshape,
                                                        const core::Pose& T_object_hand_start,
                                                        const MeshGraspParams& params = {});

/// The outcome of planning: the grasps and what happened to the candidates.
struct MeshGraspPlan {
  /// The candidates whose fingers all touched, force closure first, then by epsilon, then in
  /// candidate order; duplicates removed.
  std::vector<MeshGrasp> grasps;
  std::size_t candidates = 0;  ///< simulated (approaches × preshapes)
  std::size_t no_contact = 0;
  std::size_t collision_at_start = 0;
  std::size_t fingers_missed = 0;
  std::size_t duplicates = 0;
  std::size_t force_closure = 0;  ///< among `grasps`
};

/// Plans grasps of the mesh (object frame) from primitives fitted to it (same frame, e.g.
/// fit_primitives(surface_samples(mesh, n)).front(), or several parts): for each primitive's
/// approaches and each preshape, the hand starts on the approach line outside the object's
/// bounding sphere with the approach's axes and is simulated. Throws std::invalid_argument as
/// simulate_grasp does, for an empty primitive list, for a primitive of non-finite or negative
/// size, or an unknown preshape name in params.preshapes.
[[nodiscard]] WSM_GRASP_EXPORT MeshGraspPlan
plan_mesh_grasps(const MeshGraspTarget& target, const std::vector<Primitive>& primitives,
                 const Hand& hand, const MeshGraspParams& params = {});

/// The same on a mesh (builds its MeshGraspTarget).
[[nodiscard]] WSM_GRASP_EXPORT MeshGraspPlan
plan_mesh_grasps(const core::Mesh& mesh, const std::vector<Primitive>& primitives, const Hand& hand,
                 const MeshGraspParams& params = {});

}  // namespace wsm::grasp
