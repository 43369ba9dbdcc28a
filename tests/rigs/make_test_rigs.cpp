// SPDX-License-Identifier: GPL-3.0-or-later
// Writes the skinning tests' rigs as GLB files into a folder: limb.glb, finger.glb,
// humanoid.glb (tests/support/test_rigs.h says how each is made).
#include <cstdio>
#include <fstream>
#include <string>

#include "test_rigs.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_test_rigs FOLDER\n");
    return 1;
  }
  using namespace ballmesh::test;
  const std::pair<const char*, TestRig> rigs[] = {
      {"limb.glb", two_bone_limb()}, {"finger.glb", three_joint_finger()}, {"humanoid.glb", humanoid()}};
  for (const auto& [name, rig] : rigs) {
    const std::string path = std::string(argv[1]) + "/" + name;
    std::ofstream out(path, std::ios::binary);
    out << rig_glb(rig);
    if (!out) {
      std::fprintf(stderr, "make_test_rigs: cannot write %s\n", path.c_str());
      return 1;
    }
  }
  return 0;
}
