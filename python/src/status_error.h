// SPDX-License-Identifier: GPL-3.0-or-later
// A failed ballmesh::Status on its way to Python, raised there as the ballmesh.errors class
// of its code (python/ballmesh/errors.py) with the library's message.
#pragma once

#include <exception>

#include <pybind11/pybind11.h>

#include <ballmesh/status.h>

namespace ballmesh::python {

class StatusError : public std::exception {
 public:
  explicit StatusError(Status status) : status_(std::move(status)) {}
  const Status& status() const noexcept { return status_; }
  const char* what() const noexcept override { return status_.message.c_str(); }

 private:
  Status status_;
};

// Throws StatusError unless the status is ok.
inline void check(const Status& status) {
  if (!status.ok()) throw StatusError(status);
}

// An InvalidArgument for a bad Python argument: ballmesh.InvalidArgumentError (a ValueError).
[[noreturn]] void invalid_argument(const std::string& message);

// Registers the translator that turns a StatusError into its Python class.
void register_status_errors(pybind11::module_& module);

}  // namespace ballmesh::python
