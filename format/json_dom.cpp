#include "format/json_dom.hpp"

#include <charconv>
#include <limits>

namespace sm::format {

namespace {

using nlohmann::json;

class CapturingDomBuilder {
 public:
  CapturingDomBuilder(JsonDocument& out, std::string_view capture_key, const JsonLimits& limits)
      : out_(out), capture_key_(capture_key), limits_(limits) {}

  std::string error;  // set when the builder, not the lexer, stopped the parse

  bool null() { return capturing_ ? refuse("null") : put(json(nullptr)); }
  bool boolean(bool v) { return capturing_ ? refuse("a boolean") : put(json(v)); }
  bool number_integer(json::number_integer_t v) {
    if (capturing_) {
      out_.captured.push_back(v);
      return true;
    }
    return put(json(v));
  }
  bool number_unsigned(json::number_unsigned_t v) {
    if (capturing_) {
      if (v > static_cast<json::number_unsigned_t>(std::numeric_limits<std::int64_t>::max())) return refuse("an integer beyond 2^63 - 1");
      out_.captured.push_back(static_cast<std::int64_t>(v));
      return true;
    }
    return put(json(v));
  }
  bool number_float(json::number_float_t v, const json::string_t&) {
    return capturing_ ? refuse("a number with a fraction or exponent") : put(json(v));
  }
  bool string(json::string_t& v) {
    if (!capturing_) return put(json(std::move(v)));
    std::int64_t n = 0;
    const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), n);
    if (v.empty() || ec != std::errc() || end != v.data() + v.size()) return refuse("the string \"" + v.substr(0, 40) + "\"");
    out_.captured.push_back(n);
    ++out_.captured_strings;
    return true;
  }
  bool binary(json::binary_t&) {
    error = "binary values are not JSON";
    return false;
  }
  bool start_object(std::size_t) { return capturing_ ? refuse("an object") : open(json::value_t::object); }
  bool start_array(std::size_t) {
    if (capturing_) return refuse("an array");
    if (stack_.size() == 1 && stack_.back()->is_object() && !capture_key_.empty() && key_ == capture_key_) {
      capturing_ = true;
      out_.captured_present = true;
      out_.captured.clear();
      return true;
    }
    return open(json::value_t::array);
  }
  bool end_object() { return close(); }
  bool end_array() {
    if (capturing_) {
      capturing_ = false;
      return true;
    }
    return close();
  }
  bool key(json::string_t& k) {
    // The captured array never enters the DOM, so its repeat is told by having been captured.
    const bool captured_before = stack_.size() == 1 && out_.captured_present && !capture_key_.empty() && k == capture_key_;
    if (captured_before || stack_.back()->contains(k)) {
      if (limits_.reject_duplicate_keys) {
        error = where() + "duplicate field \"" + k + "\"";
        return false;
      }
      out_.duplicate_keys.push_back(path(k));
    }
    key_ = std::move(k);
    return true;
  }
  bool parse_error(std::size_t position, const std::string&, const nlohmann::detail::exception& e) {
    std::string what = e.what();
    // "[json.exception.parse_error.101] parse error at line 1, column 5: …" → "parse error at …"
    if (const auto cut = what.find("] "); what.starts_with("[json.exception") && cut != std::string::npos)
      what.erase(0, cut + 2);
    error_byte = position;
    error = "invalid JSON: " + what;
    return false;
  }

  std::optional<std::size_t> error_byte;

 private:
  bool refuse(const std::string& what) {
    error = std::string(capture_key_) + "[" + std::to_string(out_.captured.size()) + "] is " + what + ", not an integer";
    return false;
  }
  // "a.b[3]": how the open container is reached from the root.
  std::string path() const {
    std::string p;
    for (const auto& s : path_)
      if (!s.empty()) p += (p.empty() || s.front() == '[' ? "" : ".") + s;
    return p;
  }
  std::string path(const std::string& leaf) const {
    const std::string p = path();
    return p + (p.empty() || leaf.front() == '[' ? "" : ".") + leaf;
  }
  // "a.b[3]: " for a message about the open container, nothing at the root.
  std::string where() const {
    const std::string p = path();
    return p.empty() ? p : p + ": ";
  }
  json* insert(json v) {
    if (stack_.empty()) {
      out_.root = std::move(v);
      return &out_.root;
    }
    json& top = *stack_.back();
    if (top.is_array()) {
      auto& a = top.get_ref<json::array_t&>();
      a.push_back(std::move(v));
      return &a.back();
    }
    auto& o = top.get_ref<json::object_t&>();
    json& slot = o[key_];  // a repeated key: the later value wins, as in nlohmann's own parser
    slot = std::move(v);
    return &slot;
  }
  bool put(json v) {
    insert(std::move(v));
    return true;
  }
  bool open(json::value_t type) {
    if (stack_.size() >= limits_.max_depth) {
      error = where() + "nesting deeper than " + std::to_string(limits_.max_depth) + " levels";
      return false;
    }
    std::string segment;
    if (!stack_.empty()) segment = stack_.back()->is_array() ? "[" + std::to_string(stack_.back()->size()) + "]" : key_;
    // The parent does not grow while this child is open, so the pointer stays valid.
    stack_.push_back(insert(json(type)));
    path_.push_back(std::move(segment));
    return true;
  }
  bool close() {
    stack_.pop_back();
    path_.pop_back();
    return true;
  }

  JsonDocument& out_;
  std::string_view capture_key_;
  JsonLimits limits_;
  bool capturing_ = false;
  std::vector<json*> stack_;
  std::vector<std::string> path_;
  std::string key_;
};

}  // namespace

std::string json_where(const std::string& source, const std::string& path) { return source + ": " + path; }

Result<JsonDocument> parse_json(std::string_view text, const std::string& source, std::string_view capture_key,
                                const JsonLimits& limits) {
  JsonDocument out;
  // At least two characters an entry ("5,"): reserving a third of the text avoids regrowth.
  if (!capture_key.empty()) out.captured.reserve(text.size() / 3);
  CapturingDomBuilder builder(out, capture_key, limits);
  bool parsed = false;
  try {
    parsed = json::sax_parse(text.begin(), text.end(), &builder, json::input_format_t::json, true, false);
  } catch (const std::exception& e) {  // nlohmann throws only on misuse; still never crash on input
    return Error(ErrorCode::corrupt_data, std::string("invalid JSON: ") + e.what(), source);
  }
  if (!parsed) {
    const std::string byte = builder.error_byte ? "byte " + std::to_string(*builder.error_byte) : "";
    const std::string where = byte.empty() || source.empty() ? source + byte : source + ": " + byte;
    return Error(ErrorCode::corrupt_data, builder.error.empty() ? "invalid JSON" : builder.error, where);
  }
  return out;
}

}  // namespace sm::format
