// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/core/stage_timer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "wsm/core/format.h"

namespace wsm::core {

StageTimer::Scope::Scope(StageTimer& timer, std::string name)
    : timer_(&timer), name_(std::move(name)), start_(std::chrono::steady_clock::now()) {}

StageTimer::Scope::~Scope() {
  try {
    stop();
  } catch (...) {
    // A destructor must not throw; the only failure here is running out of memory while
    // adding a new stage, and then the measurement is dropped.
  }
}

void StageTimer::Scope::stop() {
  if (stopped_) return;
  stopped_ = true;
  const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - start_;
  timer_->record(name_, elapsed.count());
}

void StageTimer::record(std::string_view name, double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) {
    throw std::invalid_argument(format_message("wsm::core::StageTimer::record", "seconds=",
                                               seconds, " for stage '", name, "' must be >= 0"));
  }
  const std::lock_guard lock(mutex_);
  auto it = std::find_if(records_.begin(), records_.end(),
                         [&](const StageRecord& r) { return r.name == name; });
  if (it == records_.end()) {
    records_.push_back({std::string(name), seconds, 1});
  } else {
    it->seconds += seconds;
    ++it->calls;
  }
}

std::vector<StageRecord> StageTimer::records() const {
  const std::lock_guard lock(mutex_);
  return records_;
}

double StageTimer::total_seconds() const {
  const std::lock_guard lock(mutex_);
  double total = 0;
  for (const auto& r : records_) total += r.seconds;
  return total;
}

std::string StageTimer::table() const {
  const std::vector<StageRecord> rows = records();
  double total = 0;
  std::size_t name_width = 5;  // "total"
  for (const auto& r : rows) {
    total += r.seconds;
    name_width = std::max(name_width, r.name.size());
  }
  const int w = static_cast<int>(name_width);
  std::string out;
  char line[256];
  std::snprintf(line, sizeof line, "%-*s %10s %7s\n", w, "stage", "time [ms]", "share");
  out += line;
  for (const auto& r : rows) {
    const double share = total > 0 ? 100.0 * r.seconds / total : 0.0;
    std::snprintf(line, sizeof line, "%-*.*s %10.2f %6.1f%%\n", w, 200, r.name.c_str(),
                  r.seconds * 1e3, share);
    out += line;
  }
  std::snprintf(line, sizeof line, "%-*s %10.2f %6.1f%%\n", w, "total", total * 1e3,
                rows.empty() ? 0.0 : 100.0);
  out += line;
  return out;
}

}  // namespace wsm::core
