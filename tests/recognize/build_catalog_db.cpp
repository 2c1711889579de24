// SPDX-License-Identifier: BSD-3-Clause
// Writes the simulator catalog's object database once for the recognition tests (a CTest
// fixture), so that each test process loads it instead of rendering it again.
#include <cstdio>

#include "wsm/recognize/object_database.h"
#include "wsm/sim/objects.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: build_catalog_db OUT_DIR\n");
    return 2;
  }
  wsm::recognize::ObjectDatabase db;
  for (const wsm::sim::ObjectModel& m : wsm::sim::known_catalog()) {
    db.objects.push_back(wsm::recognize::build_object_entry(m.name, m.mesh));
  }
  wsm::recognize::save_database(argv[1], db);
  return 0;
}
