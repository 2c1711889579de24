// SPDX-License-Identifier: BSD-3-Clause
// Links wsm::io from an installed tree, writes a cloud and reads it back.
#include <cstdio>
#include <filesystem>

#include "wsm/io/pcd.h"

int main() {
  wsm::core::Cloud cloud = wsm::core::Cloud::unorganized(2);
  cloud.positions[1] = {1, 2, 3};
  const std::string bytes = wsm::io::encode_pcd(cloud);
  const wsm::core::Cloud back = wsm::io::parse_pcd(bytes, "consumer.pcd");
  const bool ok = back.size() == 2 && back.positions[1] == cloud.positions[1];
  std::printf("wsm consumer: %s\n", ok ? "ok" : "MISMATCH");
  return ok ? 0 : 1;
}
