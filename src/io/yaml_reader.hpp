#pragma once
// Reading YAML input strictly, shared by the waypoint and world readers: every key checked
// against the allowed ones, every number finite, every error an InputError naming the
// source, the line and the key. Internal to src/io.
#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <set>
#include <string>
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
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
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
