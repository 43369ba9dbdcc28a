// SPDX-License-Identifier: GPL-3.0-or-later
#include <ballmesh/context.h>
#include <ballmesh/status.h>
#include <ballmesh/version.h>

#include "detail/scratch.h"

namespace ballmesh {

const char* status_code_name(StatusCode code) noexcept {
  switch (code) {
    case StatusCode::Ok: return "ok";
    case StatusCode::InvalidArgument: return "invalid argument";
    case StatusCode::ParseError: return "parse error";
    case StatusCode::Unsupported: return "unsupported";
    case StatusCode::DegenerateInput: return "degenerate input";
    case StatusCode::OutOfMemory: return "out of memory";
    case StatusCode::IoError: return "i/o error";
    case StatusCode::Cancelled: return "cancelled";
    case StatusCode::Internal: return "internal error";
    case StatusCode::MeshCheckFailed: return "mesh check failed";
  }
  return "unknown";
}

const char* version_string() noexcept { return BALLMESH_VERSION_STRING; }

Context::Context() noexcept : Context(ContextHooks{}) {}
Context::Context(const ContextHooks& hooks) noexcept : hooks_(hooks) {
  try {
    scratch_ = std::make_unique<Scratch>();
  } catch (...) {
    // Without scratch memory builds allocate their own buffers (build_mesh checks).
  }
}
Context::~Context() = default;

}  // namespace ballmesh
