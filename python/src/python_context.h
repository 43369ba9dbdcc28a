// SPDX-License-Identifier: GPL-3.0-or-later
// One library call from Python: a Context whose threads are the caller's choice, whose
// progress reaches a Python callable and whose log reaches Python's `logging` ("ballmesh"),
// and which cancels on Ctrl-C. The call itself runs without the GIL.
#pragma once

#include <memory>

#include <pybind11/pybind11.h>

#include <ballmesh/context.h>
#include <ballmesh/parallel.h>
#include <ballmesh/status.h>

namespace ballmesh::python {

class PythonCall {
 public:
  // threads: 0 = all cores (oneTBB), 1 = the calling thread only, n = at most n threads.
  // progress: None, or a callable (stage: str, fraction: float) whose False cancels.
  PythonCall(int threads, pybind11::object progress);
  ~PythonCall();
  PythonCall(const PythonCall&) = delete;
  PythonCall& operator=(const PythonCall&) = delete;

  Context& context() noexcept { return context_; }

  // Runs `call` (returning a Status) without the GIL; then raises what the callbacks caught
  // (KeyboardInterrupt, the progress callable's own exception), or the status's error class.
  template <typename Call>
  void run(Call&& call) {
    Status status;
    {
      pybind11::gil_scoped_release released;
      status = call(context_);
    }
    finish(status);
  }

 private:
  static bool on_progress(void* user, const char* stage, double fraction) noexcept;
  static void on_log(void* user, LogLevel level, const char* message) noexcept;
  void finish(const Status& status);

  TbbParallel parallel_;
  Context context_;
  pybind11::object progress_;
  pybind11::object logger_;
  std::unique_ptr<pybind11::error_already_set> raised_;  // caught in a callback, raised after
};

}  // namespace ballmesh::python
