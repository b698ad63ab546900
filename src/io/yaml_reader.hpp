#pragma once
// Reading YAML input strictly, shared by the waypoint and world readers: every key checked
// against the allowed ones, every number finite, every error an InputError naming the
// source, the line and the key. Internal to src/io.
#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <algorithm>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "csv_text.hpp"
#include "flatflight/error.hpp"

namespace flatflight::io::detail {

// 1-based line of a node (0 when unknown).
inline int line_of(const YAML::Node& node) {
  const YAML::Mark m = node.Mark();
  return m.line >= 0 ? m.line + 1 : 0;
}

// What a node holds, for "expected ..., got ..." messages.
inline std::string node_text(const YAML::Node& node) {
  if (node.IsScalar()) return quote_token(node.Scalar());  // cut: never echo a huge token
  if (node.IsSequence()) return "a list";
  if (node.IsMap()) return "a mapping";
  return "nothing";
}

// Joins a field path: "a" + "b" = "a.b", "" + "b" = "b".
inline std::string join_field(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

inline std::string index_field(const std::string& parent, std::size_t i) {
  return parent + "[" + std::to_string(i) + "]";
}

// The line where a second YAML document starts, 0 when there is none. A line that starts with
// "---" or "..." followed by a space or its end is a document marker wherever it appears (YAML
// 1.2, c-forbidden), so the text alone tells: a second "---" after the first document began,
// or content after a "...". (YAML::Load reads the first document and drops the rest without a
// word, and YAML::LoadAll loops forever on some malformed input, e.g. ",a: 1".)
inline int second_document_line(std::string_view text) {
  bool started = false;  // the first document has begun ("---" or content)
  bool ended = false;    // ... and a "..." ended it
  int line = 0;
  for (std::size_t start = 0; start < text.size();) {
    ++line;
    const std::size_t end = std::min(text.find('\n', start), text.size());
    const std::string_view l = text.substr(start, end - start);
    start = end + 1;
    const bool marker = (l.substr(0, 3) == "---" || l.substr(0, 3) == "...") &&
                        (l.size() == 3 || l[3] == ' ' || l[3] == '\t' || l[3] == '\r');
    if (marker && l[0] == '-') {
      if (started) return line;
      started = true;
      continue;
    }
    if (marker) {
      ended = started;
      continue;
    }
    const std::string_view t = trim(l);
    if (t.empty() || t.front() == '#' || (t.front() == '%' && (!started || ended))) continue;
    if (ended) return line;
    started = true;
  }
  return 0;
}

struct YamlReader {
  const std::string& source;

  [[noreturn]] void fail(const std::string& field, const std::string& message,
                         const YAML::Node& node) const {
    throw InputError(field, message, source, line_of(node));
  }

  double number(const YAML::Node& node, const std::string& field) const {
    double v = 0.0;
    if (!node.IsScalar() || !parse_finite(trim(node.Scalar()), v)) {
      fail(field, "expected a finite number, got " + node_text(node), node);
    }
    return v;
  }

  double positive(const YAML::Node& node, const std::string& field) const {
    const double v = number(node, field);
    if (!(v > 0.0)) fail(field, "must be positive, got " + node.Scalar(), node);
    return v;
  }

  double non_negative(const YAML::Node& node, const std::string& field) const {
    const double v = number(node, field);
    if (!(v >= 0.0)) fail(field, "must not be negative, got " + node.Scalar(), node);
    return v;
  }

  // A whole number in [lo, hi].
  int integer(const YAML::Node& node, const std::string& field, int lo, int hi) const {
    const double v = number(node, field);
    if (v != static_cast<double>(static_cast<long long>(v)) || v < lo || v > hi) {
      fail(field,
           "expected a whole number from " + std::to_string(lo) + " to " + std::to_string(hi) +
               ", got " + node.Scalar(),
           node);
    }
    return static_cast<int>(v);
  }

  std::string word(const YAML::Node& node, const std::string& field) const {
    if (!node.IsScalar()) fail(field, "expected a word, got " + node_text(node), node);
    return node.Scalar();
  }

  // Map entries checked against the allowed keys (and for duplicates).
  std::vector<std::pair<std::string, YAML::Node>> entries(
      const YAML::Node& map, const std::string& field, const std::set<std::string>& allowed) const {
    if (!map.IsMap()) fail(field, "expected a mapping, got " + node_text(map), map);
    std::vector<std::pair<std::string, YAML::Node>> out;
    std::set<std::string> seen;
    for (auto it = map.begin(); it != map.end(); ++it) {
      if (!it->first.IsScalar()) fail(field, "keys must be words", it->first);
      const std::string key = it->first.Scalar();
      const std::string path = join_field(field, key);
      if (!allowed.count(key)) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        fail(path, "unknown key (expected one of: " + list + ")", it->first);
      }
      if (!seen.insert(key).second) fail(path, "given twice", it->first);
      out.emplace_back(key, it->second);
    }
    return out;
  }

  // A list (any length up to max_items).
  void require_list(const YAML::Node& node, const std::string& field, std::size_t max_items) const {
    if (!node.IsSequence()) fail(field, "expected a list, got " + node_text(node), node);
    if (node.size() > max_items) {
      fail(field,
           "holds " + std::to_string(node.size()) + " items, at most " + std::to_string(max_items) +
               " are read",
           node);
    }
  }

  Eigen::Vector3d vector3(const YAML::Node& node, const std::string& field) const {
    if (!node.IsSequence() || node.size() != 3) {
      fail(field, "expected [x, y, z], got " + node_text(node), node);
    }
    Eigen::Vector3d p;
    for (int d = 0; d < 3; ++d) p[d] = number(node[d], index_field(field, d));
    return p;
  }
};

}  // namespace flatflight::io::detail
