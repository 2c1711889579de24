// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Cuts the arm out of a read URDF (private): chain, kept links, fingers, TCP, self-collision
// pairs.

#include <memory>

#include "model_data.h"
#include "urdf_tree.h"

namespace wsm::robot::detail {

[[nodiscard]] std::shared_ptr<const RobotModel::Data> build_model(const UrdfTree& tree,
                                                                  const RobotLoadParams& params);

}  // namespace wsm::robot::detail
