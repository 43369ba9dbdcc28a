// SPDX-License-Identifier: GPL-3.0-or-later
// Progress reporting and cancellation inside a build.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <thread>

#include <ballmesh/context.h>

namespace ballmesh::detail {

// Safe to call from parallel tasks: only the thread that made it forwards reports to the
// callback (the context's contract); every thread sees a cancellation.
class Progress {
 public:
  explicit Progress(const ContextHooks& hooks) noexcept
      : hooks_(hooks), owner_(std::this_thread::get_id()) {}

  // The progress of a build inside this one (a tile), made on any thread: it has no
  // callbacks of its own (its stages are not the caller's), reports `*done` of `total` to
  // `parent` as `stage`, and stops when `parent` is cancelled.
  Progress(Progress& parent, const char* stage, const std::atomic<std::size_t>* done, std::size_t total) noexcept
      : hooks_(parent.hooks_), owner_(std::this_thread::get_id()), parent_(&parent), parent_stage_(stage),
        parent_done_(done), parent_total_(total) {
    hooks_.progress = nullptr;
    hooks_.log = nullptr;
  }

  // Reports `done` of `total` for a stage; returns false when the caller cancelled.
  // Cheap to call often: it forwards at most about 100 reports per stage.
  bool report(const char* stage, std::size_t done, std::size_t total) {
    if (cancelled_.load(std::memory_order_relaxed)) return false;
    if (parent_) {
      if (!parent_->report(parent_stage_, parent_done_->load(std::memory_order_relaxed), parent_total_))
        cancelled_ = true;
      return !cancelled_;
    }
    if (!hooks_.progress || std::this_thread::get_id() != owner_) return true;
    const double fraction = total == 0 ? 1.0 : double(std::min(done, total)) / double(total);
    if (stage == last_stage_ && fraction < last_fraction_ + 0.01 && fraction < 1.0) return true;
    last_stage_ = stage;
    last_fraction_ = fraction;
    if (!hooks_.progress(hooks_.progress_user, stage, fraction)) cancelled_ = true;
    return !cancelled_;
  }
  bool cancelled() const noexcept { return cancelled_; }
  const ContextHooks& hooks() const noexcept { return hooks_; }

  void log(LogLevel level, const char* message) const {
    if (hooks_.log) hooks_.log(hooks_.log_user, level, message);
  }

 private:
  ContextHooks hooks_;
  std::thread::id owner_;
  const char* last_stage_ = nullptr;
  double last_fraction_ = 0;
  std::atomic<bool> cancelled_{false};
  Progress* parent_ = nullptr;
  const char* parent_stage_ = nullptr;
  const std::atomic<std::size_t>* parent_done_ = nullptr;
  std::size_t parent_total_ = 0;
};

}  // namespace ballmesh::detail
