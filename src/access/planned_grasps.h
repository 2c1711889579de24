// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The planned grasps of a target tested at run time (seed 002 §IV-C: the grasp database
// "searched at run time for a grasp the arm can execute without collision"), with the
// visibility tests of seed 000 §4.1 along each grasp's own approach line.

#include <vector>

#include "access/access_views.h"
#include "wsm/access/accessibility.h"
#include "wsm/grasp/primitives.h"
#include "wsm/recognize/object_database.h"

namespace wsm::access::detail {

/// Throws std::invalid_argument naming `where`, the object and the grasp's index unless
/// grasps[i] (for each i in `indices`) is a finite rigid transform with a finite width ≥ 0 and
/// a quality in [0, 1].
void check_planned_grasps(const std::vector<recognize::Grasp>& grasps, const std::vector<int>& indices,
                          const std::string& object, const char* where);

/// Tests grasps[i] for each i in `indices` (object frame; the gripper frame of GripperParams).
/// Grasps whose approach directions agree within params.planned_direction_tolerance_rad share
/// one view, appended to result.directions (planned = true) with the target's visibility test;
/// each grasp is then tested at its own roll about the view and its own position (its origin
/// on the pixel corner nearest to it: at most half a pixel off along each image axis). A
/// grasp that passes becomes a GraspCandidate in result.grasps (unsorted) at exactly its
/// planned pose; every grasp gets a record in result.planned. With params.database_grasps
/// only the stroke and the fingertips' place on the target are tested (seed 000 Table 2's
/// baseline). `open_around` (object frame), when set, is an unknown cluster's containing
/// volume whose fitted surface the grasps were planned on: the true object lies between the
/// two, so the jaws open to clear the volume where their stroke allows (at least its extent
/// across the grasp plus the clearances, never less than for the grasp's own width).
void test_planned_grasps(AccessViews& views, const std::vector<recognize::Grasp>& grasps,
                         const std::vector<int>& indices, const AccessParams& params, AccessResult& result,
                         const grasp::Primitive* open_around = nullptr);

}  // namespace wsm::access::detail
