// SPDX-License-Identifier: BSD-3-Clause
#include "workspace_target.h"

#include <stdexcept>

#include "wsm/recognize/object_database.h"

namespace wsm::cli {

std::size_t target_index(const scene::WorkspaceModel& m, int id, const std::string& scene) {
  if (m.objects.empty()) throw std::invalid_argument(scene + " holds no object: nothing to reach");
  if (id >= 0) {
    const int i = m.find_object(id);
    if (i < 0) {
      std::string ids;
      for (const auto& o : m.objects) ids += (ids.empty() ? "" : ", ") + std::to_string(o.id);
      throw std::invalid_argument("--target " + std::to_string(id) + ": no object with that id in " + scene +
                                  " (ids: " + ids + ")");
    }
    return static_cast<std::size_t>(i);
  }
  for (std::size_t i = 0; i < m.objects.size(); ++i) {
    if (m.objects[i].target) return i;
  }
  throw std::invalid_argument(scene + " names no target object: choose one with --target ID");
}

void use_database_entry(scene::WorkspaceModel& model, std::size_t target, const std::string& db_path) {
  const recognize::ObjectDatabase db = recognize::load_database(db_path);
  const int e = db.find(model.objects[target].name);
  if (e < 0) {
    throw std::invalid_argument("--db " + db_path + " has no entry '" + model.objects[target].name +
                                "' (the target's model): its accessible directions and grasps are unknown there");
  }
  model.objects[target].access = db.objects[static_cast<std::size_t>(e)].access;
  model.objects[target].grasps = db.objects[static_cast<std::size_t>(e)].grasps;
}

}  // namespace wsm::cli
