// SPDX-License-Identifier: GPL-3.0-or-later
#include "python_context.h"

#include "status_error.h"

namespace py = pybind11;

namespace ballmesh::python {

PythonCall::PythonCall(int threads, py::object progress) : progress_(std::move(progress)) {
  if (threads < 0) invalid_argument("threads: expected 0 (all cores) or a positive count, got " + std::to_string(threads));
  if (!progress_.is_none() && !PyCallable_Check(progress_.ptr()))
    invalid_argument("progress: expected a callable (stage, fraction) or None");
  logger_ = py::module_::import("logging").attr("getLogger")("ballmesh");
  ContextHooks hooks;
  parallel_.threads = threads;
  use_tbb(hooks, parallel_);
  // Always set: it is where Ctrl-C is noticed, as well as where the callable is called.
  hooks.progress = &PythonCall::on_progress;
  hooks.progress_user = this;
  hooks.log = &PythonCall::on_log;
  hooks.log_user = this;
  context_.set_hooks(hooks);
}

PythonCall::~PythonCall() = default;

bool PythonCall::on_progress(void* user, const char* stage, double fraction) noexcept {
  auto* self = static_cast<PythonCall*>(user);
  py::gil_scoped_acquire gil;
  if (self->raised_) return false;
  try {
    // Signals are only delivered to Python's main thread; elsewhere this is a no-op.
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    if (!self->progress_.is_none()) {
      py::object answer = self->progress_(stage, fraction);
      if (!answer.is_none() && !py::bool_(answer)) return false;
    }
    return true;
  } catch (py::error_already_set& e) {
    self->raised_ = std::make_unique<py::error_already_set>(std::move(e));
  } catch (...) {
    PyErr_SetString(PyExc_RuntimeError, "ballmesh: the progress callback failed");
    self->raised_ = std::make_unique<py::error_already_set>();  // fetches the error just set
  }
  return false;
}

void PythonCall::on_log(void* user, LogLevel level, const char* message) noexcept {
  auto* self = static_cast<PythonCall*>(user);
  py::gil_scoped_acquire gil;
  const char* method = level == LogLevel::Debug     ? "debug"
                       : level == LogLevel::Info    ? "info"
                       : level == LogLevel::Warning ? "warning"
                                                    : "error";
  try {
    self->logger_.attr(method)("%s", message);
  } catch (py::error_already_set& e) {
    e.discard_as_unraisable("ballmesh log callback");
  } catch (...) {
  }
}

void PythonCall::finish(const Status& status) {
  if (raised_) {
    std::unique_ptr<py::error_already_set> raised = std::move(raised_);
    throw std::move(*raised);
  }
  check(status);
}

}  // namespace ballmesh::python
