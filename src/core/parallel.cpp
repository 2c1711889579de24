// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/core/parallel.h"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace wsm::core {

namespace {

// True on a thread while it runs chunks of a parallel job (callers and workers alike): a nested
// call then runs inline instead of locking the pool's mutex again from the thread that holds it.
thread_local bool in_job = false;

struct InJob {
  bool previous = in_job;
  InJob() { in_job = true; }
  ~InJob() { in_job = previous; }
};

// Worker threads kept for the life of the process: starting threads per call cost more than
// the per-frame loops they run (tens of microseconds each, many calls per frame). One job at a
// time; a call while a job runs (from a worker, or another thread) runs its chunks inline.
class Pool {
 public:
  ~Pool() {
    {
      const std::lock_guard lock(m_);
      stop_ = true;
    }
    wake_.notify_all();
    for (auto& t : threads_) t.join();
  }

  // False when the pool is busy (the caller then runs the chunks itself).
  bool run(std::size_t chunks, std::size_t helpers, const std::function<void(std::size_t)>& fn) {
    std::unique_lock busy(busy_, std::try_to_lock);
    if (!busy.owns_lock()) return false;
    {
      const std::lock_guard lock(m_);
      while (threads_.size() < helpers) threads_.emplace_back([this] { work(); });
      fn_ = &fn;
      chunks_ = chunks;
      next_ = 0;
      wanted_ = helpers, joined_ = 0, running_ = 0;
      error_ = nullptr;
      failed_ = false;
      ++generation_;
    }
    wake_.notify_all();
    run_chunks();
    {
      std::unique_lock lock(m_);
      finished_.wait(lock, [&] { return joined_ == wanted_ && running_ == 0; });
      fn_ = nullptr;
    }
    if (error_) std::rethrow_exception(error_);
    return true;
  }

 private:
  void work() {
    std::uint64_t seen = 0;
    std::unique_lock lock(m_);
    for (;;) {
      // Jobs come in bursts (several per plane, a few planes per frame): spin a little before
      // sleeping, since waking a sleeping thread costs tens of microseconds on a VM.
      if (generation_ == seen && !stop_) {
        lock.unlock();
        for (int spin = 0; spin < 20000 && generation_.load(std::memory_order_acquire) == seen; ++spin) {
#if defined(__x86_64__) || defined(__i386__)
          __builtin_ia32_pause();
#endif
        }
        lock.lock();
      }
      wake_.wait(lock, [&] { return stop_ || (generation_ != seen && joined_ < wanted_); });
      if (stop_) return;
      seen = generation_;
      ++joined_, ++running_;
      lock.unlock();
      {
        const InJob mark;
        run_chunks();
      }
      lock.lock();
      if (--running_ == 0 && joined_ == wanted_) finished_.notify_all();
    }
  }

  void run_chunks() {
    for (std::size_t c = next_++; c < chunks_ && !failed_; c = next_++) {
      try {
        (*fn_)(c);
      } catch (...) {
        const std::lock_guard lock(error_mutex_);
        if (!error_) error_ = std::current_exception();
        failed_ = true;
      }
    }
  }

  std::mutex busy_, m_, error_mutex_;
  std::condition_variable wake_, finished_;
  std::vector<std::thread> threads_;
  const std::function<void(std::size_t)>* fn_ = nullptr;
  std::size_t chunks_ = 0, wanted_ = 0, joined_ = 0, running_ = 0;
  std::atomic<std::size_t> next_{0};
  std::atomic<bool> failed_{false};
  std::exception_ptr error_;
  std::atomic<std::uint64_t> generation_{0};
  bool stop_ = false;
};

Pool& pool() {
  static Pool p;
  return p;
}


}  // namespace

int resolve_threads(int threads) {
  if (threads >= 1) return threads;
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

void parallel_chunks(std::size_t chunks, int threads, const std::function<void(std::size_t)>& fn) {
  const std::size_t workers = std::min<std::size_t>(chunks, static_cast<std::size_t>(resolve_threads(threads)));
  const bool nested = in_job;
  const InJob mark;
  if (workers > 1 && !nested && pool().run(chunks, workers - 1, fn)) return;
  for (std::size_t c = 0; c < chunks; ++c) fn(c);
}

}  // namespace wsm::core
