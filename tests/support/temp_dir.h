// SPDX-License-Identifier: GPL-3.0-or-later
// Temporary folders for the tests, removed with everything in them when the test program
// exits: the suite leaves nothing behind in the system's temporary folder.
#pragma once

#include <csignal>
#include <cstdlib>
#include <sys/resource.h>
#include <filesystem>
#include <mutex>
#include <string>
#include <vector>

namespace ballmesh::test {

class TempDirs {
 public:
  // A new empty folder /tmp/ballmesh-<tag>-XXXXXX (or under $TMPDIR).
  static std::string make(const std::string& tag) {
    const char* base = std::getenv("TMPDIR");
    std::string tmpl = std::string(base && *base ? base : "/tmp") + "/ballmesh-" + tag + "-XXXXXX";
    if (!mkdtemp(tmpl.data())) return {};
    TempDirs& self = instance();
    const std::lock_guard<std::mutex> lock(self.mutex_);
    self.dirs_.push_back(tmpl);
    return tmpl;
  }

 private:
  static TempDirs& instance() {
    static TempDirs dirs;
    return dirs;
  }
  ~TempDirs() {
    std::error_code ec;
    for (const std::string& d : dirs_) std::filesystem::remove_all(d, ec);
  }
  std::mutex mutex_;
  std::vector<std::string> dirs_;
};

// While alive, writes past `bytes` in any file fail (RLIMIT_FSIZE, SIGXFSZ ignored): a disk
// that fills up halfway through an output, which root's permissions cannot fake.
class FileSizeLimit {
 public:
  explicit FileSizeLimit(rlim_t bytes) {
    getrlimit(RLIMIT_FSIZE, &old_);
    old_handler_ = std::signal(SIGXFSZ, SIG_IGN);
    rlimit lim = old_;
    lim.rlim_cur = bytes;
    setrlimit(RLIMIT_FSIZE, &lim);
  }
  ~FileSizeLimit() {
    setrlimit(RLIMIT_FSIZE, &old_);
    std::signal(SIGXFSZ, old_handler_);
  }
  FileSizeLimit(const FileSizeLimit&) = delete;
  FileSizeLimit& operator=(const FileSizeLimit&) = delete;

 private:
  rlimit old_{};
  void (*old_handler_)(int) = nullptr;
};

}  // namespace ballmesh::test
