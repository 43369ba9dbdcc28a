// SPDX-License-Identifier: GPL-3.0-or-later
#include <ballmesh/exporters/mesh_stream.h>

#include <new>
#include <string>

#include "atomic_file.h"
#include "mesh_records.h"

namespace ballmesh::exporters {

struct MeshFileStream::Impl {
  Impl(const std::string& p, MeshFileFormat f) : path(p), format(f), file(p) {}

  // Writes the buffer out once it holds this much.
  static constexpr std::size_t kFlushBytes = std::size_t(4) << 20;

  // The sink's callbacks run through this: no exception crosses back into the sender.
  template <class F>
  bool shielded(F&& f) noexcept {
    try {
      return f();
    } catch (const std::bad_alloc&) {
      if (status.ok()) status = Status::failure(StatusCode::OutOfMemory, path, ": out of memory");
    } catch (...) {
      if (status.ok()) status = Status::failure(StatusCode::Internal, path, ": unexpected error");
    }
    return false;
  }
  bool fail(Status st) {
    if (status.ok()) status = std::move(st);
    return false;
  }
  bool flush(bool all) {
    if (!status.ok()) return false;
    if (!all && buffer.size() < kFlushBytes) return true;
    if (Status st = file.write(buffer); !st.ok()) return fail(st);
    buffer.clear();
    return true;
  }
  bool begin(std::uint64_t v, std::uint64_t t) {
    if (begun) return fail({StatusCode::InvalidArgument, path + ": the mesh began twice"});
    begun = true;
    vertex_count = v;
    triangle_count = t;
    if (format == MeshFileFormat::Obj) detail::append_obj_header(buffer);
    else detail::append_ply_header(buffer, v, t, format == MeshFileFormat::Ply);
    return flush(false);
  }
  bool vertices(const double* xyz, const std::uint32_t* balls, std::size_t count) {
    if (!begun || triangles_seen > 0 || vertices_seen + count > vertex_count)
      return fail({StatusCode::InvalidArgument, path + ": vertices came out of turn or past the count announced"});
    for (std::size_t v = 0; v < count; ++v) {
      if (format == MeshFileFormat::Obj) detail::append_obj_vertex(buffer, xyz + 3 * v);
      else detail::append_ply_vertex(buffer, xyz + 3 * v, balls[3 * v], format == MeshFileFormat::Ply);
    }
    vertices_seen += count;
    return flush(false);
  }
  bool triangles(const std::uint32_t* corners, std::size_t count) {
    if (!begun || vertices_seen != vertex_count || triangles_seen + count > triangle_count)
      return fail({StatusCode::InvalidArgument, path + ": triangles came out of turn or past the count announced"});
    for (std::size_t t = 0; t < count; ++t) {
      for (int k = 0; k < 3; ++k)
        if (corners[3 * t + k] >= vertex_count)
          return fail({StatusCode::InvalidArgument, path + ": a triangle's corner is past the vertices"});
      if (format == MeshFileFormat::Obj) detail::append_obj_face(buffer, corners + 3 * t);
      else detail::append_ply_face(buffer, corners + 3 * t, format == MeshFileFormat::Ply);
    }
    triangles_seen += count;
    return flush(false);
  }

  std::string path;
  MeshFileFormat format;
  detail::AtomicFile file;
  std::string buffer;
  Status status;
  bool begun = false;
  std::uint64_t vertex_count = 0, triangle_count = 0, vertices_seen = 0, triangles_seen = 0;
};

MeshFileStream::MeshFileStream(const std::string& path, MeshFileFormat format) noexcept {
  try {
    impl_ = std::make_unique<Impl>(path, format);
    impl_->status = impl_->file.status();
  } catch (...) {
    impl_.reset();
  }
}

MeshFileStream::~MeshFileStream() = default;

MeshSink MeshFileStream::sink() noexcept {
  MeshSink s;
  s.user = impl_.get();
  s.begin = [](void* user, std::uint64_t v, std::uint64_t t) {
    auto* impl = static_cast<Impl*>(user);
    return impl && impl->shielded([&] { return impl->begin(v, t); });
  };
  s.vertices = [](void* user, const double* xyz, const std::uint32_t* balls, std::size_t count) {
    auto* impl = static_cast<Impl*>(user);
    return impl && impl->shielded([&] { return impl->vertices(xyz, balls, count); });
  };
  s.triangles = [](void* user, const std::uint32_t* corners, const std::uint32_t*, std::size_t count) {
    auto* impl = static_cast<Impl*>(user);
    return impl && impl->shielded([&] { return impl->triangles(corners, count); });
  };
  return s;
}

Status MeshFileStream::finish() noexcept {
  if (!impl_) return {StatusCode::OutOfMemory, "out of memory"};
  Impl& m = *impl_;
  try {
    if (!m.status.ok()) return m.status;
    if (!m.begun || m.vertices_seen != m.vertex_count || m.triangles_seen != m.triangle_count) {
      m.fail({StatusCode::InvalidArgument, m.path + ": the mesh ended before all it announced came"});
      return m.status;
    }
    if (!m.flush(true)) return m.status;
    if (Status st = m.file.commit(); !st.ok()) m.fail(st);
    return m.status;
  } catch (...) {
    return {StatusCode::OutOfMemory, m.path + ": out of memory"};
  }
}

Status MeshFileStream::status() const noexcept {
  if (!impl_) return {StatusCode::OutOfMemory, "out of memory"};
  try {
    return impl_->status;
  } catch (...) {
    return {StatusCode::OutOfMemory, "out of memory"};
  }
}

}  // namespace ballmesh::exporters
