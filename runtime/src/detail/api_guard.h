// SPDX-License-Identifier: GPL-3.0-or-later
// The public API's boundary: no exception leaves an entry point (STYLE.md; the headers say
// noexcept). An entry point runs its body through guarded_call.
#pragma once

#include <exception>
#include <new>

#include <ballmesh/status.h>

namespace ballmesh::detail {

template <class F>
Status guarded_call(F&& f) noexcept {
  try {
    return f();
  } catch (const std::bad_alloc&) {
    return Status::failure(StatusCode::OutOfMemory, "out of memory");
  } catch (const std::exception& e) {
    return Status::failure(StatusCode::Internal, "unexpected error: ", e.what());
  } catch (...) {
    return Status::failure(StatusCode::Internal, "unexpected error");
  }
}

}  // namespace ballmesh::detail
