// SPDX-License-Identifier: BSD-3-Clause
#include "viewer_assets.h"

#include <cstdlib>
#include <string>
#include <system_error>
#include <vector>

namespace wsm::cli {

namespace {

bool has_report(const std::filesystem::path& dir) {
  std::error_code ec;
  return !dir.empty() && std::filesystem::is_regular_file(dir / "report.html", ec);
}

}  // namespace

std::optional<std::filesystem::path> find_viewer_assets() {
  std::vector<std::filesystem::path> candidates;
  if (const char* env = std::getenv("WSM_VIEWER_ASSETS"); env != nullptr && *env != '\0') {
    candidates.emplace_back(env);
  }
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec && !exe.empty()) {
    candidates.push_back(exe.parent_path().parent_path() / "share" / "wsm" / "viewer-assets");
  }
#ifdef WSM_VIEWER_ASSETS_BUILD_DIR
  candidates.emplace_back(WSM_VIEWER_ASSETS_BUILD_DIR);
#endif
  for (const auto& dir : candidates) {
    if (has_report(dir)) return dir.lexically_normal();
  }
  return std::nullopt;
}

}  // namespace wsm::cli
