// SPDX-License-Identifier: GPL-3.0-or-later
// Runs the Khronos glTF-Validator (tests/gltf/validate.cjs under Node) on one file. The test
// target defines BALLMESH_NODE, BALLMESH_VALIDATE_SCRIPT and BALLMESH_NPM_PREFIX.
#pragma once

#include <sys/wait.h>

#include <cstdio>
#include <string>
#include <utility>

namespace ballmesh::test {

// The script's exit code (0: no error and no warning) and its output: the summary line
// "errors N warnings N infos N", then the messages.
inline std::pair<int, std::string> khronos_validator(const std::string& file) {
  const std::string cmd = std::string(BALLMESH_NODE) + " " + BALLMESH_VALIDATE_SCRIPT + " " + BALLMESH_NPM_PREFIX +
                          " '" + file + "' 2>&1";
  std::string out;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return {-1, "cannot run node"};
  char line[1024];
  while (fgets(line, sizeof line, p)) out += line;
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

}  // namespace ballmesh::test
