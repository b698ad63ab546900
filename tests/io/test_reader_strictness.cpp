// What the readers refuse that the parsing libraries let through: a JSON key given twice
// (nlohmann::json keeps one of them), a second YAML document (yaml-cpp's Load reads only the
// first); and JSON errors after parsing name their line (the DOM keeps no positions).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "../support/expect_error.hpp"
#include "flatflight/error.hpp"
#include "flatflight/io/trajectory_json.hpp"
#include "flatflight/io/waypoints.hpp"

namespace {

namespace io = flatflight::io;
using flatflight::InputError;

using Error = flatflight::testing::Thrown;

template <class F>
Error error_of(F&& f) {
  return flatflight::testing::thrown_by(f);
}

const std::string kGood = R"({
  "format": "flatflight-trajectory",
  "version": 1,
  "dimension": 1,
  "degree": 1,
  "axes": ["yaw"],
  "durations": [1, 2],
  "coefficients": [
    [[0, 1], [1, 1]]
  ]
})";

std::string insert_after_line(const std::string& text, int line, const std::string& add) {
  std::size_t at = 0;
  for (int k = 0; k < line; ++k) at = text.find('\n', at) + 1;
  return text.substr(0, at) + add + text.substr(at);
}

}  // namespace

TEST(ReaderStrictness, DuplicateJsonKeysAreErrors) {
  ASSERT_EQ(error_of([] { io::parse_trajectory_json(kGood, "t.json"); }).kind, "nothing");
  // Every top-level key, given again after "coefficients": [...] closes.
  for (const std::string& key :
       std::vector<std::string>{"format", "version", "dimension", "degree", "axes", "durations",
                                "coefficients", "comment"}) {
    std::string text = kGood;
    if (key == "comment") text = insert_after_line(text, 1, "  \"comment\": \"a\",\n");
    const std::string value = key == "format"         ? "\"flatflight-trajectory\""
                              : key == "axes"         ? "[\"yaw\"]"
                              : key == "durations"    ? "[1, 2]"
                              : key == "coefficients" ? "[[[0, 1], [1, 1]]]"
                                                      : (key == "comment" ? "\"b\"" : "1");
    const int before = key == "comment" ? 12 : 11;  // the line of the second one
    text = insert_after_line(text, before - 1, "  ,\"" + key + "\": " + value + "\n");
    const Error e = error_of([&] { io::parse_trajectory_json(text, "t.json"); });
    ASSERT_TRUE((e.kind == "InputError")) << key;
    EXPECT_EQ(e.what, "t.json:" + std::to_string(before) + ": " + key + ": given twice") << text;
  }
  // Nested objects too, and keys spelled with escapes.
  const Error nested = error_of([] {
    io::parse_trajectory_json(R"({"comment": "x", "x": {"a": 1, "b": 2, "a": 3}})", "t.json");
  });
  EXPECT_EQ(nested.what, "t.json:1: x.a: given twice");
  const Error escaped =
      error_of([] { io::parse_trajectory_json(R"({"degree": 1, "d\u0065gree": 1})", "t.json"); });
  EXPECT_EQ(escaped.what, "t.json:1: degree: given twice");
}

TEST(ReaderStrictness, JsonErrorsAfterParsingNameTheirLine) {
  const auto replaced = [](const std::string& from, const std::string& to) {
    std::string s = kGood;
    return s.replace(s.find(from), from.size(), to);
  };
  struct Case {
    std::string text, what;
  };
  const Case cases[] = {
      {replaced("\"version\": 1", "\"version\": 2"),
       "t.json:3: version: unsupported (this reader knows version 1)"},
      {replaced("\"durations\": [1, 2]", "\"durations\": [1, -2]"),
       "t.json:7: durations[1]: must be positive"},
      {replaced("[1, 1]]", "[1, \"1\"]]"), "t.json:9: coefficients[0][1][1]: expected a number"},
      {replaced("\"axes\": [\"yaw\"]", "\"axes\": [1]"), "t.json:6: axes: expected strings"},
      {replaced("\"degree\": 1,", "\"degree\": 1, \"units\": \"m\","),
       "t.json:5: units: unknown key"},
      {replaced("\"dimension\": 1", "\"dimension\": 2"),
       "t.json:4: dimension: says 2 but \"coefficients\" has 1 axes"},
  };
  for (const auto& c : cases) {
    EXPECT_EQ(error_of([&] { io::parse_trajectory_json(c.text, "t.json"); }).what, c.what);
  }
}

TEST(ReaderStrictness, ASecondYamlDocumentIsAnError) {
  const std::string doc = "waypoints:\n  - [0, 0, 1]\n  - [1, 0, 1]\n";
  ASSERT_EQ(error_of([&] { io::parse_waypoints_yaml(doc, "w.yaml"); }).kind, "nothing");
  // Markers that do not start a second document.
  for (const std::string& ok :
       {"---\n" + doc, "%YAML 1.2\n---\n" + doc, doc + "...\n", doc + "...\n# done\n",
        "# ---\n" + doc, doc + "# ---\n", "--- # first\n" + doc}) {
    const Error e = error_of([&] { io::parse_waypoints_yaml(ok, "w.yaml"); });
    EXPECT_FALSE((e.kind == "InputError")) << ok << "\n" << e.what;
  }
  const std::string second =
      "a second YAML document: a waypoint file holds one (remove the "
      "'---' that starts it, or split the file)";
  struct Case {
    std::string text;
    int line;
  };
  const Case cases[] = {
      {doc + "---\n" + doc, 4},
      {doc + "---\n", 4},
      {"---\n" + doc + "--- \n" + doc, 5},
      {doc + "...\n" + doc, 5},
      {doc + "...\n---\n" + doc, 5},
      {"---\n---\n" + doc, 2},
  };
  for (const auto& c : cases) {
    const Error e = error_of([&] { io::parse_waypoints_yaml(c.text, "w.yaml"); });
    EXPECT_EQ(e.what, "w.yaml:" + std::to_string(c.line) + ": document: " + second) << c.text;
  }
}
