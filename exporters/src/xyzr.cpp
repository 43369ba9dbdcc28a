// SPDX-License-Identifier: GPL-3.0-or-later
#include <ballmesh/exporters/xyzr.h>

#include "atomic_file.h"
#include "mesh_records.h"

namespace ballmesh::exporters {

Status write_xyzr(const std::string& path, const BallsView& balls) noexcept {
  return detail::guarded(path, [&]() -> Status {
    if (Status st = validate_balls(balls); !st.ok()) return st;
    std::string out = "# x y z r, written by ballmesh\n";
    out.reserve(balls.count * 80 + out.size());
    for (std::size_t i = 0; i < balls.count; ++i) {
      double b[4];
      read_ball(balls, i, b);
      for (int k = 0; k < 4; ++k) {
        detail::append_number(out, b[k]);
        out += k == 3 ? '\n' : ' ';
      }
    }
    return detail::write_file_atomically(path, out);
  });
}

}  // namespace ballmesh::exporters
