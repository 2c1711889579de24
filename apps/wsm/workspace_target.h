// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The target of `wsm access` and `wsm plan`: which object of a workspace model, and its
// accessible directions from an object database.
#include <cstddef>
#include <string>

#include "wsm/scene/workspace_model.h"

namespace wsm::cli {

/// Index of the object with id `id` (or, for id < 0, of the one the model marks as target).
/// Throws std::invalid_argument with a message for the user (naming the ids there are).
[[nodiscard]] std::size_t target_index(const scene::WorkspaceModel& model, int id, const std::string& scene);

/// Replaces the target's accessible directions and planned grasps by its entry's in the
/// database at `db_path`.
/// Throws when the database has no entry of the target's name.
void use_database_entry(scene::WorkspaceModel& model, std::size_t target, const std::string& db_path);

}  // namespace wsm::cli
