// SPDX-License-Identifier: GPL-3.0-or-later
// JSON for engine tools: {"balls": [[x, y, z, r], ...]} (nlohmann/json).
#include <nlohmann/json.hpp>

#include <string>

#include "common/parsers.h"
#include "common/text.h"

namespace ballmesh::importers::detail {

void parse_json_balls(const Source& src, Balls& out, ImportReport& report) {
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(src.bytes.begin(), src.bytes.end());
  } catch (const nlohmann::json::parse_error& e) {
    // e.what() reads "[json.exception.parse_error.101] parse error at line L, column C: ...".
    std::string what = e.what();
    const auto at = what.find("parse error");
    throw ParseFailure{src.name + ": " + (at == std::string::npos ? what : what.substr(at))};
  }
  if (!doc.is_object() || !doc.contains("balls"))
    throw ParseFailure{src.name + ": expected an object {\"balls\": [[x, y, z, r], ...]}"};
  const nlohmann::json& balls = doc["balls"];
  if (!balls.is_array()) throw ParseFailure{src.name + ": \"balls\" must be an array of [x, y, z, r]"};
  out.xyzr.reserve(4 * balls.size());
  for (std::size_t i = 0; i < balls.size(); ++i) {
    const nlohmann::json& b = balls[i];
    const std::string where = src.name + ": balls[" + std::to_string(i) + "]: ";
    if (!b.is_array() || b.size() != 4) throw ParseFailure{where + "expected [x, y, z, r]"};
    double v[4];
    for (int k = 0; k < 4; ++k) {
      if (!b[std::size_t(k)].is_number()) throw ParseFailure{where + "expected four numbers"};
      v[k] = b[std::size_t(k)].get<double>();
    }
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(v[k])) throw ParseFailure{where + "coordinate is not a finite number"};
    if (!std::isfinite(v[3]) || !(v[3] > 0)) throw ParseFailure{where + "expected a finite radius > 0"};
    out.xyzr.insert(out.xyzr.end(), v, v + 4);
  }
  (void)report;
}

}  // namespace ballmesh::importers::detail
