// SPDX-License-Identifier: GPL-3.0-or-later
// Running independent work through the context's parallel_for hook, or on this thread.
#pragma once

#include <cstddef>
#include <exception>
#include <mutex>

#include <ballmesh/context.h>

namespace ballmesh::detail {

// Calls body(begin, end) over [0, count). Without a hook, or for a single grain, in one call
// on this thread. An exception thrown by body (bad_alloc) is carried back and rethrown here.
// Bodies write only outputs of their own indices, and set them rather than add to them, so
// that the result is the same however the range is split, and the same if a range is run
// again (tbb_parallel_for's fallback).
template <class Body>
void parallel_for(const ContextHooks& hooks, std::size_t count, std::size_t grain, Body&& body) {
  if (count == 0) return;
  if (!hooks.parallel_for || count <= grain) {
    body(std::size_t(0), count);
    return;
  }
  struct Shared {
    Body* body;
    std::exception_ptr error;
    std::mutex mutex;
  } shared{&body, nullptr, {}};
  auto trampoline = [](void* data, std::size_t begin, std::size_t end) {
    auto* s = static_cast<Shared*>(data);
    try {
      (*s->body)(begin, end);
    } catch (...) {
      const std::lock_guard<std::mutex> lock(s->mutex);
      if (!s->error) s->error = std::current_exception();
    }
  };
  hooks.parallel_for(hooks.parallel_user, count, grain, trampoline, &shared);
  if (shared.error) std::rethrow_exception(shared.error);
}

}  // namespace ballmesh::detail
