#include "trajex/scene/json_text.h"

#include <algorithm>
#include <vector>

#include "trajex/core/error.h"

namespace trajex::scene {

namespace {

using json = nlohmann::json;

// A SAX pass that keeps the JSON path of the value being read, run only after the document
// parser has failed, to say where. nlohmann reports the byte position of every failure
// (syntax, and numbers beyond a double's range) to the handler.
class WhereItFailed : public json::json_sax_t {
 public:
  std::string pointer;
  std::size_t position = 0;
  std::string message;

  bool null() override { return value(); }
  bool boolean(bool) override { return value(); }
  bool number_integer(number_integer_t) override { return value(); }
  bool number_unsigned(number_unsigned_t) override { return value(); }
  bool number_float(number_float_t, const string_t&) override { return value(); }
  bool string(string_t&) override { return value(); }
  bool binary(binary_t&) override { return value(); }
  bool start_object(std::size_t) override {
    open_.push_back({true, 0, ""});
    return true;
  }
  bool key(string_t& k) override {
    open_.back().key = k;
    return true;
  }
  bool end_object() override {
    open_.pop_back();
    return value();
  }
  bool start_array(std::size_t) override {
    open_.push_back({false, 0, ""});
    return true;
  }
  bool end_array() override {
    open_.pop_back();
    return value();
  }
  bool parse_error(std::size_t at, const std::string&,
                   const nlohmann::detail::exception& e) override {
    position = at;
    message = e.what();
    // "[json.exception.parse_error.101] parse error at line 1, column 5: ..." → the part after
    // the last "] " (nlohmann's own location is replaced by ours).
    if (const auto cut = message.find("] "); cut != std::string::npos) message.erase(0, cut + 2);
    for (const Open& o : open_) {
      pointer += '/';
      pointer += o.object ? o.key : std::to_string(o.index);
    }
    return false;
  }

 private:
  struct Open {
    bool object;
    std::size_t index;
    std::string key;
  };
  // A value ended: the next one in an array has the next index.
  bool value() {
    if (!open_.empty() && !open_.back().object) ++open_.back().index;
    return true;
  }
  std::vector<Open> open_;
};

}  // namespace

json parseJsonText(const std::string& text, const std::string& path) {
  try {
    return json::parse(text);
  } catch (const json::exception&) {
    // Not only parse_error: a number beyond a double's range ("1e999") is an out_of_range.
  }
  WhereItFailed where;
  json::sax_parse(text, &where);
  const std::size_t at = std::min(where.position, text.size());
  const long line = 1 + static_cast<long>(std::count(text.begin(), text.begin() + at, '\n'));
  throw core::InputError(path, line,
                         "not valid JSON" + (where.pointer.empty() ? "" : " at " + where.pointer) +
                             ": " + where.message);
}

}  // namespace trajex::scene
