#include "json_scan.hpp"

#include <nlohmann/json.hpp>
#include <unordered_set>
#include <vector>

namespace flatflight::io::detail {
namespace {

struct Frame {
  bool object = false;
  std::size_t index = 0;  // arrays: the element being read
  std::string key;        // objects: the key whose value is being read
  std::unordered_set<std::string> keys;
};

std::string path_of(const std::vector<Frame>& stack) {
  std::string p;
  for (const Frame& f : stack) {
    if (f.object) {
      p += (p.empty() ? "" : ".") + f.key;
    } else {
      p += "[" + std::to_string(f.index) + "]";
    }
  }
  return p;
}

// One past the closing quote of the string starting at text[i] == '"'.
std::size_t string_end(std::string_view text, std::size_t i) {
  for (++i; i < text.size(); ++i) {
    if (text[i] == '\\') {
      ++i;
    } else if (text[i] == '"') {
      return i + 1;
    }
  }
  return text.size();
}

std::string decode_key(std::string_view quoted) {
  if (quoted.find('\\') == std::string_view::npos) {
    return std::string(quoted.substr(1, quoted.size() - 2));
  }
  const nlohmann::json j = nlohmann::json::parse(quoted, nullptr, false);
  return j.is_string() ? j.get<std::string>() : std::string(quoted);
}

// Walks a valid JSON text, calling on_key(stack, line) after each key is set as the top
// frame's key and on_value(stack, line) at the start of every value. Either returns true to
// stop.
template <class OnKey, class OnValue>
void walk(std::string_view text, OnKey on_key, OnValue on_value) {
  std::vector<Frame> stack;
  int line = 1;
  std::size_t i = text.substr(0, 3) == "\xEF\xBB\xBF" ? 3 : 0;
  while (i < text.size()) {
    const char ch = text[i];
    switch (ch) {
      case '\n':
        ++line;
        [[fallthrough]];
      case ' ':
      case '\t':
      case '\r':
      case ':':
        ++i;
        continue;
      case ',':
        if (!stack.empty() && !stack.back().object) ++stack.back().index;
        ++i;
        continue;
      case '}':
      case ']':
        if (!stack.empty()) stack.pop_back();
        ++i;
        continue;
      default:
        break;
    }
    if (ch == '"') {
      const std::size_t end = string_end(text, i);
      std::size_t next = end;
      while (next < text.size() && (text[next] == ' ' || text[next] == '\t' || text[next] == '\r' ||
                                    text[next] == '\n')) {
        ++next;
      }
      if (!stack.empty() && stack.back().object && next < text.size() && text[next] == ':') {
        stack.back().key = decode_key(text.substr(i, end - i));
        if (on_key(stack, line)) return;
      } else if (on_value(stack, line)) {
        return;
      }
      i = end;
      continue;
    }
    if (on_value(stack, line)) return;
    if (ch == '{' || ch == '[') {
      stack.emplace_back().object = ch == '{';
      ++i;
      continue;
    }
    while (i < text.size() &&
           std::string_view(",]} \t\r\n").find(text[i]) == std::string_view::npos) {
      ++i;
    }
  }
}

}  // namespace

std::optional<DuplicateKey> find_duplicate_key(std::string_view text) {
  std::optional<DuplicateKey> found;
  walk(
      text,
      [&](std::vector<Frame>& stack, int line) {
        if (stack.back().keys.insert(stack.back().key).second) return false;
        found = DuplicateKey{path_of(stack), line};
        return true;
      },
      [](std::vector<Frame>&, int) { return false; });
  return found;
}

int line_of_json_path(std::string_view text, std::string_view path) {
  int found = 0;
  const auto match = [&](std::vector<Frame>& stack, int line) {
    if (path_of(stack) != path) return false;
    found = line;
    return true;
  };
  walk(text, match, match);
  return found;
}

}  // namespace flatflight::io::detail
