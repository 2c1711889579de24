// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <chrono>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include "wsm/core/export.h"

namespace wsm::core {

/// One named stage and the wall time it took.
struct StageRecord {
  std::string name;
  double seconds = 0;
  int calls = 0;  ///< how many times the stage was recorded (durations add up)
};

/// Records named stage durations, in first-seen order, and renders them as the per-stage table
/// that wsm reports (the layout of seed 000, Table 1: stage, time in ms, share of the total).
/// Thread-safe: stages may be recorded from several threads.
class WSM_CORE_EXPORT StageTimer {
 public:
  /// Measures one stage from construction to destruction (or `stop()`), then records it.
  class Scope {
   public:
    Scope(StageTimer& timer, std::string name);
    Scope(const Scope&) = delete;
    Scope& operator=(const Scope&) = delete;
    ~Scope();
    /// Records now instead of at destruction; later calls do nothing.
    void stop();

   private:
    StageTimer* timer_;
    std::string name_;
    std::chrono::steady_clock::time_point start_;
    bool stopped_ = false;
  };

  /// Starts measuring stage `name`; the duration is added when the returned scope ends.
  [[nodiscard]] Scope scope(std::string name) { return Scope(*this, std::move(name)); }

  /// Adds `seconds` to stage `name` (created on first use). Throws std::invalid_argument for a
  /// negative or non-finite duration.
  void record(std::string_view name, double seconds);

  /// A copy of the records in first-seen order.
  [[nodiscard]] std::vector<StageRecord> records() const;

  /// Sum of all stage durations, seconds.
  [[nodiscard]] double total_seconds() const;

  /// A plain-text table: one row per stage with milliseconds and percent of the total, then
  /// the total.
  [[nodiscard]] std::string table() const;

 private:
  mutable std::mutex mutex_;
  std::vector<StageRecord> records_;
};

}  // namespace wsm::core
