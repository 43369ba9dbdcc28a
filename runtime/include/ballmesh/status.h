// SPDX-License-Identifier: GPL-3.0-or-later
// Status values returned by every public ballmesh entry point. No exception crosses the API.
#pragma once

#include <string>

namespace ballmesh {

enum class StatusCode {
  Ok = 0,
  InvalidArgument,  // the caller's input breaks a documented precondition (NaN, radius <= 0, ...)
  ParseError,       // a file could not be read as the format it claims to be
  Unsupported,      // a valid request this build cannot serve
  DegenerateInput,  // the input is valid but has no meshable union (e.g. every ball hidden)
  OutOfMemory,
  IoError,
  Cancelled,        // a progress callback returned false
  Internal,         // a bug in ballmesh: please report it with the input
  MeshCheckFailed,  // build_mesh could not make a correct mesh of this input (its own check
                    // of the output failed; the message names a ball): please report it
};

struct Status {
  StatusCode code = StatusCode::Ok;
  std::string message;  // human-readable, one line; empty when Ok

  bool ok() const noexcept { return code == StatusCode::Ok; }
  static Status success() noexcept { return {}; }
  // For catch handlers, which must not throw themselves: the code always, and the message
  // (the parts appended: strings or C strings) when there is memory left to build it.
  template <typename... Parts>
  static Status failure(StatusCode code, const Parts&... parts) noexcept {
    Status s;
    s.code = code;
    try {
      (s.message.append(parts), ...);
    } catch (...) {
      s.message.clear();
    }
    return s;
  }
};

// A short lower-case name for the code ("ok", "invalid argument", ...).
const char* status_code_name(StatusCode code) noexcept;

}  // namespace ballmesh
