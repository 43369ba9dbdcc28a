// SPDX-License-Identifier: GPL-3.0-or-later
// JSON for engine tools: {"balls": [[x, y, z, r], ...]} (other members ignored). Parsed as a
// stream of events (nlohmann/json's SAX interface), so memory is the balls read, whatever
// the file holds. A rig: {"joints": [{"name", "parent", "translation", "rotation", "scale"}],
// "balls": [[x, y, z, r, joint], ...]}, balls in the bind pose in world units, joint
// transforms local to their parent (-1 or absent: a root) as glTF's TRS.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <string>

#include <glm/mat4x4.hpp>

#include "common/parsers.h"
#include "common/text.h"
#include "gltf/gltf_data.h"

namespace ballmesh::importers::detail {
namespace {

class BallsHandler : public nlohmann::json_sax<nlohmann::json> {
 public:
  BallsHandler(Balls& out, const std::string& name) : out_(out), name_(name) {}

  bool null() override { return value("null"); }
  bool boolean(bool) override { return value("a boolean"); }
  bool number_integer(number_integer_t v) override { return number(double(v)); }
  bool number_unsigned(number_unsigned_t v) override { return number(double(v)); }
  bool number_float(number_float_t v, const string_t&) override { return number(v); }
  bool string(string_t&) override { return value("a string"); }
  bool binary(binary_t&) override { return value("binary data"); }

  bool start_object(std::size_t) override {
    ++depth_;
    if (depth_ == 1) return true;
    return in_balls() ? fail("expected [x, y, z, r]") : true;
  }
  bool end_object() override {
    --depth_;
    return true;
  }
  bool key(string_t& k) override {
    if (depth_ == 1) {
      balls_key_ = k == "balls";
      seen_joints_ = seen_joints_ || k == "joints";
    }
    return true;
  }
  bool start_array(std::size_t) override {
    ++depth_;
    if (depth_ == 1) return fail("expected an object {\"balls\": [[x, y, z, r], ...]}");
    if (depth_ == 2 && balls_key_) {
      seen_balls_ = true;
      list_ = true;
      return true;
    }
    if (depth_ == 3 && list_) {
      count_ = 0;
      return true;
    }
    return in_balls() ? fail("expected [x, y, z, r]") : true;
  }
  bool end_array() override {
    if (depth_ == 3 && list_) {
      if (count_ != 4 && count_ != 5) return fail("expected [x, y, z, r] or [x, y, z, r, joint]");
      for (int k = 0; k < 3; ++k)
        if (!std::isfinite(ball_[k])) return fail("coordinate is not a finite number");
      if (!std::isfinite(ball_[3]) || !(ball_[3] > 0)) return fail("expected a finite radius > 0");
      if (index_ > 0 && (count_ == 5) != (joints_.size() == index_))
        return fail(count_ == 5 ? "a joint, while the balls before have none" : "no joint, while the balls before have one");
      if (count_ == 5) {
        if (!(ball_[4] >= 0) || ball_[4] != std::floor(ball_[4]) || ball_[4] > 4294967040.0)
          return fail("the joint must be an index >= 0");
        joints_.push_back(std::uint32_t(ball_[4]));
      }
      out_.xyzr.insert(out_.xyzr.end(), ball_, ball_ + 4);
      ++index_;
    } else if (depth_ == 2 && list_) {
      list_ = false;
    }
    --depth_;
    return true;
  }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception& e) override {
    std::string what = e.what();
    const auto at = what.find("parse error");
    error_ = name_ + ": " + (at == std::string::npos ? what : what.substr(at));
    return false;
  }

  const std::string& error() const { return error_; }
  bool seen_balls() const { return seen_balls_; }
  bool seen_joints() const { return seen_joints_; }
  const std::vector<std::uint32_t>& joints() const { return joints_; }

 private:
  bool in_balls() const { return list_ && depth_ >= 3; }
  bool number(double v) {
    if (depth_ == 3 && list_) {
      if (count_ < 5) ball_[count_] = v;
      ++count_;
      return true;
    }
    if (depth_ == 1 && balls_key_) return fail("\"balls\" must be an array of [x, y, z, r]");
    return in_balls() || (depth_ == 2 && list_) ? fail("expected [x, y, z, r]") : true;
  }
  bool value(const char* what) {
    if (depth_ == 0) return fail("expected an object {\"balls\": [[x, y, z, r], ...]}");
    if (depth_ == 1 && balls_key_) return fail("\"balls\" must be an array of [x, y, z, r]");
    if (in_balls() || (depth_ == 2 && list_)) return fail(std::string("expected four numbers, found ") + what);
    return true;
  }
  bool fail(const std::string& what) {
    error_ = name_ + ": balls[" + std::to_string(index_) + "]: " + what;
    if (!list_) error_ = name_ + ": " + what;
    return false;
  }

  Balls& out_;
  const std::string& name_;
  std::string error_;
  int depth_ = 0;
  bool balls_key_ = false, list_ = false, seen_balls_ = false, seen_joints_ = false;
  int count_ = 0;
  double ball_[5] = {0, 0, 0, 0, 0};
  std::vector<std::uint32_t> joints_;
  std::size_t index_ = 0;
};

// n numbers from a joint's member, or the default when absent.
void read_numbers(const nlohmann::json& joint, const char* key, int n, double* out, const std::string& where) {
  if (!joint.contains(key)) return;
  const nlohmann::json& v = joint[key];
  if (!v.is_array() || int(v.size()) != n)
    throw ParseFailure{where + "\"" + key + "\" must be an array of " + std::to_string(n) + " numbers"};
  for (int k = 0; k < n; ++k) {
    if (!v[std::size_t(k)].is_number() || !std::isfinite(v[std::size_t(k)].get<double>()))
      throw ParseFailure{where + "\"" + key + "\" must hold finite numbers"};
    out[k] = v[std::size_t(k)].get<double>();
  }
}

// The "joints" array (the balls left out while parsing: they were read as a stream).
void read_joints(const Source& src, Rig& rig) {
  const auto skip_balls = [](int depth, nlohmann::json::parse_event_t event, nlohmann::json& parsed) {
    return !(depth == 1 && event == nlohmann::json::parse_event_t::key && parsed == "balls");
  };
  const nlohmann::json doc = nlohmann::json::parse(src.bytes.begin(), src.bytes.end(), skip_balls);
  const nlohmann::json& joints = doc.at("joints");
  if (!joints.is_array() || joints.empty())
    throw ParseFailure{src.name + ": \"joints\" must be a non-empty array of {\"name\", \"parent\", \"translation\", \"rotation\", \"scale\"}"};
  rig.nodes.resize(joints.size());
  for (std::size_t i = 0; i < joints.size(); ++i) {
    const std::string where = src.name + ": joints[" + std::to_string(i) + "]: ";
    const nlohmann::json& j = joints[i];
    if (!j.is_object()) throw ParseFailure{where + "expected an object"};
    RigNode& n = rig.nodes[i];
    if (j.contains("name")) {
      if (!j["name"].is_string()) throw ParseFailure{where + "\"name\" must be a string"};
      n.name = j["name"].get<std::string>();
    }
    if (j.contains("parent") && !j["parent"].is_null()) {
      if (!j["parent"].is_number_integer()) throw ParseFailure{where + "\"parent\" must be a joint index or -1"};
      const long long p = j["parent"].get<long long>();
      if (p < -1 || p >= (long long)joints.size() || p == (long long)i)
        throw ParseFailure{where + "parent " + std::to_string(p) + " is out of range (" + std::to_string(joints.size()) +
                           " joints, -1 for a root)"};
      n.parent = std::int32_t(p);
    }
    read_numbers(j, "translation", 3, n.translation, where);
    read_numbers(j, "rotation", 4, n.rotation, where);
    read_numbers(j, "scale", 3, n.scale, where);
    const double len = std::sqrt(n.rotation[0] * n.rotation[0] + n.rotation[1] * n.rotation[1] +
                                 n.rotation[2] * n.rotation[2] + n.rotation[3] * n.rotation[3]);
    if (std::fabs(len - 1) > 1e-3) throw ParseFailure{where + "\"rotation\" must be a unit quaternion [x, y, z, w]"};
  }
  for (std::size_t i = 0; i < rig.nodes.size(); ++i) {
    std::size_t steps = 0;
    for (std::int32_t p = rig.nodes[i].parent; p >= 0; p = rig.nodes[std::size_t(p)].parent)
      if (++steps > rig.nodes.size()) throw ParseFailure{src.name + ": joints[" + std::to_string(i) + "] is its own ancestor"};
    if (rig.nodes[i].parent >= 0) rig.nodes[std::size_t(rig.nodes[i].parent)].children.push_back(std::uint32_t(i));
    else rig.roots.push_back(std::uint32_t(i));
  }
}

}  // namespace

void parse_json_balls(const Source& src, Balls& out, ImportReport& report) {
  BallsHandler handler(out, src.name);
  const bool ok = nlohmann::json::sax_parse(src.bytes.begin(), src.bytes.end(), &handler);
  if (!ok) throw ParseFailure{handler.error().empty() ? src.name + ": invalid JSON" : handler.error()};
  if (!handler.seen_balls())
    throw ParseFailure{src.name + ": expected an object {\"balls\": [[x, y, z, r], ...]}"};
  const bool ball_joints = !handler.joints().empty();
  if (!handler.seen_joints()) {
    if (ball_joints)
      throw ParseFailure{src.name + ": the balls name joints ([x, y, z, r, joint]) but there is no \"joints\" array"};
    return;
  }
  if (!ball_joints && out.size())
    throw ParseFailure{src.name + ": a \"joints\" array, but the balls name no joint (expected [x, y, z, r, joint])"};
  Rig rig;
  read_joints(src, rig);
  for (std::size_t i = 0; i < handler.joints().size(); ++i)
    if (handler.joints()[i] >= rig.nodes.size())
      throw ParseFailure{src.name + ": balls[" + std::to_string(i) + "]: joint " + std::to_string(handler.joints()[i]) +
                         " is out of range (" + std::to_string(rig.nodes.size()) + " joints)"};
  // The balls are given in the bind pose: each in its joint's frame, to move with it.
  std::vector<double> rest;
  if (Status st = pose_nodes(rig, -1, 0.0, rest); !st.ok()) throw ParseFailure{src.name + ": " + st.message};
  for (std::size_t j = 0; j < rig.nodes.size(); ++j) rig.joints.push_back(std::uint32_t(j));
  for (std::size_t i = 0; i < out.size(); ++i) {
    const std::uint32_t j = handler.joints()[i];
    const glm::dmat4 w = to_mat4(&rest[16 * j]);
    double s[3];
    axis_scales(w, s);
    const double big = std::max({s[0], s[1], s[2]}), small = std::min({s[0], s[1], s[2]});
    if (!(small > 0) || big - small > kUniformScaleTolerance * big)
      throw ParseFailure{src.name + ": balls[" + std::to_string(i) + "]: joint " + std::to_string(j) +
                         " is scaled non-uniformly (" + std::to_string(s[0]) + ", " + std::to_string(s[1]) + ", " +
                         std::to_string(s[2]) + "): the ball would be an ellipsoid"};
    const double* b = &out.xyzr[4 * i];
    const glm::dvec4 local = glm::inverse(w) * glm::dvec4(b[0], b[1], b[2], 1.0);
    rig.ball_nodes.push_back(j);
    rig.ball_local.insert(rig.ball_local.end(), {local.x, local.y, local.z, b[3] / mean_scale(s)});
  }
  out.joints = handler.joints();
  if (src.rig) *src.rig = std::move(rig);
  (void)report;
}

}  // namespace ballmesh::importers::detail
