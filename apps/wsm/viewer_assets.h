// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Where the browser viewer's assets are: the folder with report.html at its top and viewer/...
// under it, that an export copies into its output folder (every file, relative paths kept).

#include <filesystem>
#include <optional>

namespace wsm::cli {

/// The viewer assets folder, the first of these that holds report.html:
///  1. $WSM_VIEWER_ASSETS;
///  2. <folder of the wsm executable>/../share/wsm/viewer-assets (the installed layout; the
///     executable's path from /proc/self/exe);
///  3. the build tree's <build>/share/wsm/viewer-assets (compile definition
///     WSM_VIEWER_ASSETS_BUILD_DIR, set by viewer/CMakeLists.txt).
/// std::nullopt when none does (e.g. a build without the viewer target). Never throws.
[[nodiscard]] std::optional<std::filesystem::path> find_viewer_assets();

}  // namespace wsm::cli
