#include "model/json_check.h"

#include <cmath>
#include <nlohmann/json.hpp>
#include <unordered_set>
#include <vector>

namespace smc::model {

namespace {

using nlohmann::json;

class Checker : public nlohmann::json_sax<json> {
 public:
  Checker(std::size_t max_depth, const char* format) : max_depth_(max_depth), format_(format) {}

  bool null() override { return value(); }
  bool boolean(bool) override { return value(); }
  bool number_integer(number_integer_t) override { return value(); }
  bool number_unsigned(number_unsigned_t) override { return value(); }
  bool number_float(number_float_t v, const string_t&) override {
    value();
    if (std::isfinite(v)) return true;
    // Only CBOR can hold one (JSON text's lexer reports 1e309 as out of range, below).
    const std::string where = path();
    error_ = (where.empty() ? std::string("the document") : where) +
             ": a number that is not finite (infinity is written \"inf\", NaN not at all)";
    return false;
  }
  bool string(string_t&) override { return value(); }
  bool binary(binary_t&) override { return value(); }

  bool start_object(std::size_t) override { return open(false); }
  bool start_array(std::size_t) override { return open(true); }
  bool end_object() override { return close(); }
  bool end_array() override { return close(); }

  bool key(string_t& k) override {
    Frame& f = frames_.back();
    f.key = k;
    if (!f.keys.insert(k).second) {
      error_ = "duplicate key " + path() + " (each key may appear once in an object)";
      return false;
    }
    return true;
  }

  bool parse_error(std::size_t, const std::string& token, const nlohmann::detail::exception& ex) override {
    if (ex.id == 406) {  // out_of_range: a number the lexer read as +-inf
      value();           // the number's own place: the lexer refused it before it was counted
      const std::string where = path();
      error_ = (where.empty() ? std::string("the document") : where) + ": the number " + token +
               " is beyond the range of a double (magnitude at most 1.7976931348623157e308)";
      return false;
    }
    // Keep the parser's text from "parse error" on: it says where and why.
    std::string what = ex.what();
    const auto at = what.find("parse error");
    if (at != std::string::npos) what.erase(0, at);
    error_ = std::string("not valid ") + format_ + " (" + what + ")";
    return false;
  }

  const std::string& error() const { return error_; }

 private:
  struct Frame {
    bool array = false;
    std::size_t next = 0;   // array: index of the next element
    std::size_t index = 0;  // array: index of the current element
    std::string key;        // object: the current key
    std::unordered_set<std::string> keys;
  };

  // Every value (scalar or container) advances its array's index.
  bool value() {
    if (!frames_.empty() && frames_.back().array) frames_.back().index = frames_.back().next++;
    return true;
  }

  bool open(bool array) {
    value();
    if (frames_.size() >= max_depth_) {
      error_ = (frames_.empty() ? std::string("the document") : path()) + ": nesting deeper than " +
               std::to_string(max_depth_) + " levels";
      return false;
    }
    frames_.push_back(Frame{array, 0, 0, {}, {}});
    return true;
  }

  bool close() {
    frames_.pop_back();
    return true;
  }

  // "gains.hosm_W", "runs[2].scenario": the keys and indices leading to the current value.
  std::string path() const {
    std::string p;
    for (const auto& f : frames_) {
      if (f.array) {
        if (f.next > 0) {  // appended piece by piece: GCC 12 warns falsely (-Wrestrict) on "[" + ...
          p += '[';
          p += std::to_string(f.index);
          p += ']';
        }
      } else if (!f.key.empty() || !f.keys.empty()) {
        if (!p.empty()) p += '.';
        p += f.key;
      }
    }
    return p;
  }

  std::size_t max_depth_;
  const char* format_;  // "JSON" or "CBOR", for messages
  std::vector<Frame> frames_;
  std::string error_;
};

}  // namespace

std::optional<std::string> check_json_text(std::string_view text, std::size_t max_depth) {
  Checker c(max_depth, "JSON");
  try {
    if (json::sax_parse(text, &c, json::input_format_t::json, true)) return std::nullopt;
  } catch (const json::exception& e) {  // not expected from a SAX parse; refuse rather than abort
    return std::string("not valid JSON (") + e.what() + ")";
  }
  return c.error().empty() ? std::string("not valid JSON") : c.error();
}

std::optional<std::string> check_cbor_bytes(std::string_view bytes, std::size_t max_depth) {
  Checker c(max_depth, "CBOR");
  try {
    if (json::sax_parse(bytes, &c, json::input_format_t::cbor, true)) return std::nullopt;
  } catch (const json::exception& e) {  // not expected from a SAX parse; refuse rather than abort
    return std::string("not valid CBOR (") + e.what() + ")";
  }
  return c.error().empty() ? std::string("not valid CBOR") : c.error();
}

}  // namespace smc::model
