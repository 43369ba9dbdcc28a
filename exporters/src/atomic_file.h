// SPDX-License-Identifier: GPL-3.0-or-later
// Writing a file so that readers see either the old file or the whole new one.
#pragma once

#include <new>
#include <string>
#include <string_view>

#include <ballmesh/status.h>

namespace ballmesh::exporters::detail {

// A file written in pieces under a temporary name in the target's directory, renamed over
// `path` by commit() once flushed; removed on any failure and by the destructor unless
// committed. Each call returns the first failure again after it.
class AtomicFile {
 public:
  explicit AtomicFile(std::string path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  Status write(std::string_view bytes);
  Status commit();
  const Status& status() const { return status_; }

 private:
  Status fail(const char* what);
  std::string path_, temp_;
  int fd_ = -1;
  bool temp_exists_ = false;
  Status status_;
};

// Writes `bytes` to a temporary file in the target's directory, flushes it, and renames it
// over `path`. The temporary file is removed on any failure.
Status write_file_atomically(const std::string& path, std::string_view bytes);

// Runs an exporter's body, turning exceptions into statuses that name the file.
template <typename F>
Status guarded(const std::string& path, F&& body) noexcept {
  try {
    return body();
  } catch (const std::bad_alloc&) {
    return {StatusCode::OutOfMemory, path + ": out of memory"};
  } catch (...) {
    return {StatusCode::Internal, path + ": unexpected error"};
  }
}

}  // namespace ballmesh::exporters::detail
