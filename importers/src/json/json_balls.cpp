// SPDX-License-Identifier: GPL-3.0-or-later
// JSON for engine tools: {"balls": [[x, y, z, r], ...]} (other members ignored). Parsed as a
// stream of events (nlohmann/json's SAX interface), so memory is the balls read, whatever
// the file holds.
#include <nlohmann/json.hpp>

#include <cmath>
#include <string>

#include "common/parsers.h"
#include "common/text.h"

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
    if (depth_ == 1) balls_key_ = k == "balls";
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
      if (count_ != 4) return fail("expected [x, y, z, r]");
      for (int k = 0; k < 3; ++k)
        if (!std::isfinite(ball_[k])) return fail("coordinate is not a finite number");
      if (!std::isfinite(ball_[3]) || !(ball_[3] > 0)) return fail("expected a finite radius > 0");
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

 private:
  bool in_balls() const { return list_ && depth_ >= 3; }
  bool number(double v) {
    if (depth_ == 3 && list_) {
      if (count_ < 4) ball_[count_] = v;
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
  bool balls_key_ = false, list_ = false, seen_balls_ = false;
  int count_ = 0;
  double ball_[4] = {0, 0, 0, 0};
  std::size_t index_ = 0;
};

}  // namespace

void parse_json_balls(const Source& src, Balls& out, ImportReport& report) {
  BallsHandler handler(out, src.name);
  const bool ok = nlohmann::json::sax_parse(src.bytes.begin(), src.bytes.end(), &handler);
  if (!ok) throw ParseFailure{handler.error().empty() ? src.name + ": invalid JSON" : handler.error()};
  if (!handler.seen_balls())
    throw ParseFailure{src.name + ": expected an object {\"balls\": [[x, y, z, r], ...]}"};
  (void)report;
}

}  // namespace ballmesh::importers::detail
