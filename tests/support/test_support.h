// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Helpers shared by the tests: where ../shared/data is, scratch folders, exception checks.

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>
#include <unistd.h>

namespace wsm::test {

/// The shared data folder: $WSM_DATA_DIR, else the compile-time default (../shared/data
/// beside the source tree).
inline std::filesystem::path data_dir() {
  if (const char* env = std::getenv("WSM_DATA_DIR")) return env;
  return WSM_TEST_DATA_DIR;
}

/// A scratch folder unique to this process and call, removed at destruction.
class ScratchDir {
 public:
  ScratchDir() {
    static std::atomic<int> counter{0};
    path_ = std::filesystem::temp_directory_path() /
            ("wsm-test-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }
  [[nodiscard]] std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

}  // namespace wsm::test

/// Skips the test with a clear message when a file or folder of ../shared/data is absent;
/// declares `var` as its full path otherwise.
#define WSM_REQUIRE_DATA(var, relative)                                                     \
  const std::filesystem::path var = ::wsm::test::data_dir() / (relative);                   \
  if (!std::filesystem::exists(var)) {                                                      \
    GTEST_SKIP() << "shared test data absent: " << var                                      \
                 << " (set WSM_DATA_DIR to the shared/data folder to run this test)";       \
  }

/// Expects `statement` to throw `type` whose what() contains `substring`.
#define EXPECT_THROW_WITH(statement, type, substring)                                        \
  do {                                                                                      \
    try {                                                                                   \
      statement;                                                                            \
      ADD_FAILURE() << "expected " #type " containing '" << (substring) << "', no throw";   \
    } catch (const type& e) {                                                               \
      EXPECT_NE(std::string(e.what()).find(substring), std::string::npos)                   \
          << "message was: " << e.what();                                                   \
    }                                                                                       \
  } while (0)
