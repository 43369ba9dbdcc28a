// SPDX-License-Identifier: GPL-3.0-or-later
// A reusable context: the hooks a build reports through and the scratch memory it keeps.
#pragma once

#include <memory>

namespace ballmesh {

enum class LogLevel { Debug, Info, Warning, Error };

// Called with a stage name ("triangulation", "classification", "patches", "cleanup") and
// the fraction of that stage done, in [0, 1]. Return false to cancel the build.
using ProgressFn = bool (*)(void* user, const char* stage, double fraction);
using LogFn = void (*)(void* user, LogLevel level, const char* message);

struct ContextHooks {
  ProgressFn progress = nullptr;
  void* progress_user = nullptr;
  LogFn log = nullptr;
  void* log_user = nullptr;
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
