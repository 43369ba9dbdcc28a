// SPDX-License-Identifier: GPL-3.0-or-later
// Built instead of openvdb_particles.cpp when OpenVDB is not installed: bench_peers asks
// have_openvdb() and prints that the peer was skipped.
#include <stdexcept>

#include "peers.h"

namespace ballmesh::bench {

bool have_openvdb() { return false; }

Mesh openvdb_particles(const std::vector<double>&, double, std::size_t&) {
  throw std::runtime_error("OpenVDB is not installed (libopenvdb-dev)");
}

}  // namespace ballmesh::bench
