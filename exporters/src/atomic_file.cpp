// SPDX-License-Identifier: GPL-3.0-or-later
#include "atomic_file.h"

#include <ballmesh/exporters/file.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace ballmesh::exporters::detail {

Status write_file_atomically(const std::string& path, std::string_view bytes) {
  if (path.empty()) return {StatusCode::InvalidArgument, "output path is empty"};
  std::string tmpl = path + ".tmp-XXXXXX";
  const int fd = mkstemp(tmpl.data());
  if (fd < 0)
    return {StatusCode::IoError, path + ": cannot create a file there (" + std::strerror(errno) + ")"};
  auto fail = [&](const char* what) {
    const std::string reason = std::strerror(errno);
    ::close(fd);
    ::unlink(tmpl.c_str());
    return Status{StatusCode::IoError, path + ": " + what + " (" + reason + ")"};
  };
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t w = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (w < 0) {
      if (errno == EINTR) continue;
      return fail("write failed");
    }
    done += std::size_t(w);
  }
  // mkstemp creates 0600; give the file the permissions of an ordinary new file. (Reading
  // the umask would mean changing it, which races with other threads.)
  if (::fchmod(fd, 0644) != 0) return fail("cannot set permissions");
  if (::fsync(fd) != 0) return fail("flush failed");
  if (::close(fd) != 0) {
    const std::string reason = std::strerror(errno);
    ::unlink(tmpl.c_str());
    return {StatusCode::IoError, path + ": close failed (" + reason + ")"};
  }
  if (std::rename(tmpl.c_str(), path.c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    ::unlink(tmpl.c_str());
    return {StatusCode::IoError, path + ": cannot replace the file (" + reason + ")"};
  }
  return Status::success();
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
