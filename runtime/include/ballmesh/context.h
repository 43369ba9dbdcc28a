// SPDX-License-Identifier: GPL-3.0-or-later
// A reusable context: the hooks a build reports through and the scratch memory it keeps.
#pragma once

#include <cstddef>
#include <memory>

namespace ballmesh {

enum class LogLevel { Debug, Info, Warning, Error };

// Called with a stage name ("triangulation", "classification", "patches", "cleanup"; a tiled
// build's "tiles", a Remesher's groups built side by side "groups") and the fraction of that
// stage done, in [0, 1]. Return false to cancel the build.
using ProgressFn = bool (*)(void* user, const char* stage, double fraction);
using LogFn = void (*)(void* user, LogLevel level, const char* message);

// A parallel loop for the library's independent work (patch tessellation, validation
// samples). It must call task(task_data, begin, end) on disjoint ranges that together cover
// [0, count), each about `grain` long or more, possibly on several threads at once, and
// return when every call has returned. It may be called again from inside a task. Tasks
// never throw. Results do not depend on how the range is split or how many threads run
// it: outputs are the same bytes with or without a parallel_for.
using ParallelTaskFn = void (*)(void* task_data, std::size_t begin, std::size_t end);
using ParallelForFn = void (*)(void* user, std::size_t count, std::size_t grain,
                               ParallelTaskFn task, void* task_data);

struct ContextHooks {
  ProgressFn progress = nullptr;
  void* progress_user = nullptr;
  LogFn log = nullptr;
  void* log_user = nullptr;
  // Unset (the default): everything runs on the calling thread; the library starts no
  // threads. ballmesh/parallel.h offers one on oneTBB. Progress and log callbacks are only
  // ever called from the thread that called the library.
  ParallelForFn parallel_for = nullptr;
  void* parallel_user = nullptr;
};

// One context per thread of use: a Context is not thread safe, distinct contexts are
// independent. Reusing a context across builds reuses its scratch buffers.
class Context {
 public:
  Context() noexcept;
  explicit Context(const ContextHooks& hooks) noexcept;
  ~Context();
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

  const ContextHooks& hooks() const noexcept { return hooks_; }
  void set_hooks(const ContextHooks& hooks) noexcept { hooks_ = hooks; }

  struct Scratch;  // private to the library
  Scratch* scratch() noexcept { return scratch_.get(); }

 private:
  ContextHooks hooks_;
  std::unique_ptr<Scratch> scratch_;
};

}  // namespace ballmesh
