#include "coba/io/json.hpp"

#include <algorithm>
#include <set>
#include <vector>

namespace coba::io {
namespace {

int line_of(std::string_view text, std::size_t upto) {
  upto = std::min(upto, text.size());
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(upto), '\n'));
}

/// nlohmann's message without its "[json.exception.parse_error.101] " prefix.
std::string without_prefix(const char* what) {
  std::string s = what;
  if (const auto colon = s.find("] "); colon != std::string::npos) s = s.substr(colon + 2);
  return s;
}

struct RepeatedKey {
  std::string pointer;
  std::string key;
};

/// Follows the parser's events to know the JSON pointer of each key, and
/// throws RepeatedKey at the first key an object already has.
class KeyTracker {
 public:
  bool operator()(int /*depth*/, nlohmann::json::parse_event_t event, nlohmann::json& parsed) {
    using Event = nlohmann::json::parse_event_t;
    switch (event) {
      case Event::object_start: frames_.push_back({true, {}, {}, 0}); break;
      case Event::array_start: frames_.push_back({false, {}, {}, 0}); break;
      case Event::key: {
        Frame& top = frames_.back();
        std::string key = parsed.get<std::string>();
        if (!top.keys.insert(key).second) throw RepeatedKey{pointer() + "/" + pointer_token(key), std::move(key)};
        top.key = std::move(key);
        break;
      }
      case Event::object_end:
      case Event::array_end:
        frames_.pop_back();
        element_done();
        break;
      case Event::value: element_done(); break;
    }
    return true;
  }

 private:
  struct Frame {
    bool object;
    std::set<std::string> keys;
    std::string key;    ///< objects: the member being read
    std::size_t index;  ///< arrays: the element being read
  };
  void element_done() {
    if (!frames_.empty() && !frames_.back().object) ++frames_.back().index;
  }
  /// The pointer of the innermost open container.
  [[nodiscard]] std::string pointer() const {
    std::string p;
    for (std::size_t k = 0; k + 1 < frames_.size(); ++k) {
      p += '/';
      p += frames_[k].object ? pointer_token(frames_[k].key) : std::to_string(frames_[k].index);
    }
    return p;
  }
  std::vector<Frame> frames_;
};

}  // namespace

std::string pointer_token(std::string_view key) {
  std::string out;
  out.reserve(key.size());
  for (const char c : key) {
    if (c == '~') out += "~0";
    else if (c == '/') out += "~1";
    else out += c;
  }
  return out;
}

bool parse_json(std::string_view text, nlohmann::json& doc, InputError& error) {
  try {
    KeyTracker tracker;
    doc = nlohmann::json::parse(text.begin(), text.end(), std::ref(tracker));
    return true;
  } catch (const RepeatedKey& e) {
    error.path = e.pointer;
    error.message = "malformed JSON: the key \"" + e.key + "\" appears twice in one object (JSON keys must be unique)";
    return false;
  } catch (const nlohmann::json::parse_error& e) {
    error.line = line_of(text, e.byte == 0 ? 0 : e.byte - 1);
    error.message = "malformed JSON: " + without_prefix(e.what());
    return false;
  } catch (const nlohmann::json::exception& e) {
    // A number too large for a double ("number overflow parsing '1e999'"):
    // no position is given, so find the literal it names.
    const std::string what = without_prefix(e.what());
    const auto q0 = what.find('\''), q1 = what.rfind('\'');
    if (q0 != std::string::npos && q1 > q0) {
      const auto at_byte = text.find(std::string_view(what).substr(q0 + 1, q1 - q0 - 1));
      if (at_byte != std::string_view::npos) error.line = line_of(text, at_byte);
    }
    error.message = "malformed JSON: " + what;
    return false;
  }
}

}  // namespace coba::io
