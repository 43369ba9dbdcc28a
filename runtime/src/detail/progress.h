// SPDX-License-Identifier: GPL-3.0-or-later
// Progress reporting and cancellation inside a build.
#pragma once

#include <cstddef>

#include <ballmesh/context.h>

namespace ballmesh::detail {

class Progress {
 public:
  explicit Progress(const ContextHooks& hooks) noexcept : hooks_(hooks) {}

  // Reports `done` of `total` for a stage; returns false when the caller cancelled.
  // Cheap to call often: it forwards at most about 100 reports per stage.
  bool report(const char* stage, std::size_t done, std::size_t total) {
    if (cancelled_) return false;
    if (!hooks_.progress) return true;
    if (total > 100 && done != total && done % (total / 100) != 0) return true;
    const double fraction = total == 0 ? 1.0 : double(done) / double(total);
    cancelled_ = !hooks_.progress(hooks_.progress_user, stage, fraction);
    return !cancelled_;
  }
  bool cancelled() const noexcept { return cancelled_; }

  void log(LogLevel level, const char* message) const {
    if (hooks_.log) hooks_.log(hooks_.log_user, level, message);
  }

 private:
  ContextHooks hooks_;
  bool cancelled_ = false;
};

}  // namespace ballmesh::detail
