// SPDX-License-Identifier: GPL-3.0-or-later
#include "atomic_file.h"

#include <ballmesh/exporters/file.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <utility>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace ballmesh::exporters::detail {

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)) {
  if (path_.empty()) {
    status_ = {StatusCode::InvalidArgument, "output path is empty"};
    return;
  }
  temp_ = path_ + ".tmp-XXXXXX";
  fd_ = mkstemp(temp_.data());
  temp_exists_ = fd_ >= 0;
  if (fd_ < 0) status_ = {StatusCode::IoError, path_ + ": cannot create a file there (" + std::strerror(errno) + ")"};
}

AtomicFile::~AtomicFile() {
  if (fd_ >= 0) ::close(fd_);
  if (temp_exists_) ::unlink(temp_.c_str());
}

Status AtomicFile::fail(const char* what) {
  const std::string reason = std::strerror(errno);
  ::close(fd_);
  fd_ = -1;
  ::unlink(temp_.c_str());
  temp_exists_ = false;
  status_ = {StatusCode::IoError, path_ + ": " + what + " (" + reason + ")"};
  return status_;
}

Status AtomicFile::write(std::string_view bytes) {
  if (!status_.ok()) return status_;
  if (fd_ < 0) return status_ = {StatusCode::Internal, path_ + ": written after it was committed"};
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t w = ::write(fd_, bytes.data() + done, bytes.size() - done);
    if (w < 0) {
      if (errno == EINTR) continue;
      return fail("write failed");
    }
    done += std::size_t(w);
  }
  return status_;
}

Status AtomicFile::commit() {
  if (!status_.ok() || fd_ < 0) return status_;  // (committed already)
  // mkstemp creates 0600; give the file the permissions of an ordinary new file. (Reading
  // the umask would mean changing it, which races with other threads.)
  if (::fchmod(fd_, 0644) != 0) return fail("cannot set permissions");
  if (::fsync(fd_) != 0) return fail("flush failed");
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) {
    const std::string reason = std::strerror(errno);
    ::unlink(temp_.c_str());
    temp_exists_ = false;
    return status_ = {StatusCode::IoError, path_ + ": close failed (" + reason + ")"};
  }
  if (std::rename(temp_.c_str(), path_.c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    ::unlink(temp_.c_str());
    temp_exists_ = false;
    return status_ = {StatusCode::IoError, path_ + ": cannot replace the file (" + reason + ")"};
  }
  temp_exists_ = false;
  return status_;
}

Status write_file_atomically(const std::string& path, std::string_view bytes) {
  AtomicFile file(path);
  if (Status st = file.write(bytes); !st.ok()) return st;
  return file.commit();
}

}  // namespace ballmesh::exporters::detail

namespace ballmesh::exporters {

Status write_file(const std::string& path, std::string_view bytes) noexcept {
  try {
    return detail::write_file_atomically(path, bytes);
  } catch (...) {
    return Status::failure(StatusCode::IoError, path, ": cannot write");
  }
}

}  // namespace ballmesh::exporters
