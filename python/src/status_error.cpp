// SPDX-License-Identifier: GPL-3.0-or-later
#include "status_error.h"

namespace py = pybind11;

namespace ballmesh::python {

void invalid_argument(const std::string& message) {
  throw StatusError(Status::failure(StatusCode::InvalidArgument, message));
}

void register_status_errors(py::module_& module) {
  // Imported once, when the first error is raised, so that `import ballmesh._ballmesh` alone
  // works too (the errors module is plain Python beside it).
  py::register_exception_translator([](std::exception_ptr thrown) {
    try {
      if (thrown) std::rethrow_exception(thrown);
    } catch (const StatusError& e) {
      try {
        py::object classes = py::module_::import("ballmesh.errors");
        py::object cls = classes.attr("_error_class")(static_cast<int>(e.status().code));
        py::object error = cls(e.status().message);
        PyErr_SetObject(cls.ptr(), error.ptr());
      } catch (py::error_already_set& failed) {
        failed.restore();  // the errors module itself failed: raise what it raised
      }
    }
  });
  (void)module;
}

}  // namespace ballmesh::python
