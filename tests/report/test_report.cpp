// The report writer: decimation that keeps every extreme, escaping of the inlined data, the
// input contract (what is read, what an error names), and the page's assembly.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <string>

#include "../support/run_cli.hpp"
#include "flatflight/error.hpp"
#include "flatflight/io/report.hpp"

namespace {

namespace fs = std::filesystem;
using flatflight::InputError;
using nlohmann::json;
namespace io = flatflight::io;

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("flatflight_test_report_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void write(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

// A flight log in the contract's columns: a hover with a spike in the position error at row
// `spike` and a known rotor-speed maximum.
std::string fly_log(int rows, int spike) {
  std::string s =
      "t,x,y,z,vx,vy,vz,qw,qx,qy,qz,wx,wy,wz,thrust,mx,my,mz,w1,w2,w3,w4,w1_cmd,w2_cmd,w3_cmd,"
      "w4_cmd,x_ref,y_ref,z_ref,yaw_ref,position_error,attitude_error\n";
  for (int k = 0; k < rows; ++k) {
    const double t = 0.01 * k;
    const double e = k == spike ? 0.5 : 0.001 * (1.0 + std::sin(t));
    const double w = k == spike ? 2400.0 : 1800.0;
    char line[512];
    std::snprintf(line, sizeof(line),
                  "%.10g,%.6g,0,1,0,0,0,1,0,0,0,0,0,0,0.2943,0,0,0,%g,1800,1800,1800,1800,1800,"
                  "1800,1800,%.6g,0,1,0,%.6g,0.001\n",
                  t, 0.1 * t, w, 0.1 * t, e);
    s += line;
  }
  return s;
}

const char* kFlySummary = R"({"source": "w.yaml", "vehicle": "crazyflie", "controller": "geometric",
  "feasible": true, "feasibility": "feasible", "diverged": false, "message": "",
  "rms_position_error_m": 0.002, "max_tilt_rad": 0.5})";

json data_of(const fs::path& dir, const io::ReportOptions& o = {}) {
  return json::parse(io::report_data_json(dir, o));
}

const json& plot_by_id(const json& d, const std::string& id) {
  for (const auto& g : d["groups"]) {
    for (const auto& p : g["plots"]) {
      if (p["id"] == id) return p;
    }
  }
  throw std::runtime_error("no plot " + id);
}

template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(ReportDecimation, KeepsTheMinimumAndMaximumOfEveryBucket) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::vector<double> v(100'003);
  for (auto& x : v) x = noise(rng);
  v[51'234] = 40.0, v[777] = -40.0;  // isolated extremes
  const std::size_t buckets = 500;
  const auto idx = io::min_max_indices(v, buckets);
  ASSERT_LE(idx.size(), 2 * buckets + 2);
  EXPECT_EQ(idx.front(), 0u);
  EXPECT_EQ(idx.back(), v.size() - 1);
  EXPECT_TRUE(std::is_sorted(idx.begin(), idx.end()));
  EXPECT_EQ(std::adjacent_find(idx.begin(), idx.end()), idx.end());
  EXPECT_NE(std::find(idx.begin(), idx.end(), 51'234u), idx.end());
  EXPECT_NE(std::find(idx.begin(), idx.end(), 777u), idx.end());
  // Independent: over any run of 1000 samples, the kept samples reach the run's own extremes
  // wherever the run covers whole buckets (each bucket is about 200 samples).
  for (std::size_t start = 0; start + 1000 < v.size(); start += 997) {
    const std::size_t b0 = (start * buckets + v.size() - 1) / v.size();  // first whole bucket
    const std::size_t b1 = b0 + 4;
    const std::size_t i0 = b0 * v.size() / buckets, i1 = b1 * v.size() / buckets;
    const double hi =
        *std::max_element(v.begin() + static_cast<long>(i0), v.begin() + static_cast<long>(i1));
    const double lo =
        *std::min_element(v.begin() + static_cast<long>(i0), v.begin() + static_cast<long>(i1));
    double kept_hi = -1e300, kept_lo = 1e300;
    for (const std::size_t i : idx) {
      if (i >= i0 && i < i1) kept_hi = std::max(kept_hi, v[i]), kept_lo = std::min(kept_lo, v[i]);
    }
    ASSERT_EQ(kept_hi, hi) << "samples " << i0 << ".." << i1;
    ASSERT_EQ(kept_lo, lo) << "samples " << i0 << ".." << i1;
  }
}

TEST(ReportDecimation, ShortSeriesAreKeptWhole) {
  const std::vector<double> v = {3, 1, 2, 5, 4};
  const auto idx = io::min_max_indices(v, 2);
  EXPECT_EQ(idx, (std::vector<std::size_t>{0, 1, 2, 3, 4}));
}

TEST(ReportEscape, ScriptClosersCannotAppearAndTheValueReadsBack) {
  const std::string nasty = "</script><script>alert(1)</script><!-- </SCRIPT";
  const std::string text = json({{"name", nasty}}).dump();
  const std::string escaped = io::escape_json_for_script(text);
  EXPECT_EQ(escaped.find('<'), std::string::npos);
  EXPECT_EQ(json::parse(escaped)["name"], nasty);
}

TEST(ReportContract, FlyFolder) {
  const fs::path dir = fresh_dir("fly");
  write(dir / "log.csv", fly_log(40'000, 31'337));
  write(dir / "summary.json", kFlySummary);
  const json d = data_of(dir);
  EXPECT_EQ(d["kind"], "fly");
  EXPECT_EQ(d["passed"], true);
  ASSERT_EQ(d["vehicles"].size(), 1u);
  const json& v = d["vehicles"][0];
  EXPECT_EQ(v["name"], "crazyflie");
  EXPECT_EQ(v["samples"], 40'000);
  EXPECT_LE(v["replay"]["t"].size(), io::ReportOptions{}.max_frames + 1);
  EXPECT_EQ(v["geometry"]["rotors"].size(), 4u);
  ASSERT_TRUE(v.contains("reference"));
  // The spike survives decimation: the position-error trace holds it, at its time.
  const json& tr = plot_by_id(d, "v0-position-error")["traces"][0];
  EXPECT_LE(tr["y"].size(), 2 * io::ReportOptions{}.plot_buckets + 2);
  const auto it = std::max_element(tr["y"].begin(), tr["y"].end());
  EXPECT_DOUBLE_EQ(it->get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(tr["x"][static_cast<std::size_t>(it - tr["y"].begin())].get<double>(), 313.37);
  // Limits reached: the rotor maximum is the log's, against the crazyflie's 2500 rad/s.
  bool found = false;
  for (const auto& r : d["limits_reached"]) {
    if (r["label"] == "rotor speed, actual (max)") {
      found = true;
      EXPECT_DOUBLE_EQ(r["value"].get<double>(), 2400.0);
      EXPECT_FALSE(r["reached"].get<bool>());
    }
  }
  EXPECT_TRUE(found);
  // The criteria a fly summary states: feasibility and divergence.
  ASSERT_EQ(d["criteria"].size(), 2u);
  EXPECT_EQ(d["criteria"][1]["name"], "did not diverge");
  // Metrics keep the summary's own numbers, units from the key's suffix.
  bool rms = false;
  for (const auto& m : d["metrics"]) {
    if (m["label"] == "rms position error") rms = m["value"] == 0.002 && m["unit"] == "m";
  }
  EXPECT_TRUE(rms);
}

TEST(ReportContract, MultiVehicleRunWithPhasesContactsAndWorld) {
  const fs::path dir = fresh_dir("run");
  write(dir / "a.csv", fly_log(300, 100));
  write(dir / "b.csv", fly_log(300, 200));
  write(dir / "summary.json", R"({"kind": "run", "scenario": "two", "vehicles": [
      {"name": "a", "preset": "crazyflie", "log": "a.csv", "metrics": {"max_position_error_m": 0.5},
       "criteria": [{"name": "max position error", "value": 0.5, "limit": 0.1, "passed": false,
                     "series": "position_error"}]},
      {"name": "b", "preset": "no-such-preset", "log": "b.csv"}],
    "phases": [{"vehicle": "a", "name": "takeoff", "start": 0, "end": 1},
               {"name": "hover", "start": 1}],
    "contacts": [{"time": 1.5, "vehicles": ["a", "b"], "point": [1, 2, 3]},
                 {"time": 2.0, "vehicles": ["b", "ground"]}]})");
  write(dir / "world.json", R"({"boxes": [{"min": [0, 0, 0], "max": [1, 1, 1]}],
    "polytopes": [{"normals": [[0,0,-1],[-1,0,0],[0,-1,0],[1,1,1]], "offsets": [0,0,0,1]}],
    "windows": [{"center": [2, 0, 1], "normal": [1, 0, 0], "long_axis": [0, 1, 0],
                 "long_side": 0.3, "short_side": 0.08}]})");
  const json d = data_of(dir);
  EXPECT_EQ(d["kind"], "run");
  EXPECT_EQ(d["passed"], false);
  ASSERT_EQ(d["vehicles"].size(), 2u);
  EXPECT_EQ(d["phases"][0]["vehicle"], 0);
  EXPECT_EQ(d["phases"][1]["vehicle"], -1);
  EXPECT_DOUBLE_EQ(d["phases"][1]["end"].get<double>(), 2.99);  // open end: the log's end
  EXPECT_EQ(d["contacts"][0]["vehicles"], json::array({0, 1}));
  EXPECT_EQ(d["contacts"][1]["vehicles"], json::array({1, -1}));
  EXPECT_EQ(d["contacts"][1]["label"], "b / ground");
  EXPECT_EQ(d["world"]["windows"][0]["thickness"], 0.02);  // the documented default
  EXPECT_EQ(d["groups"][0]["id"], "all");                  // overview first
  // The criterion's limit is drawn on vehicle a's position-error plot, and on the overview.
  EXPECT_EQ(plot_by_id(d, "v0-position-error")["hlines"][0]["y"], 0.1);
  EXPECT_EQ(plot_by_id(d, "all-position_error")["hlines"][0]["y"], 0.1);
  EXPECT_TRUE(plot_by_id(d, "v1-position-error")["hlines"].empty());
  // The overview refers to the vehicles' traces instead of copying them.
  EXPECT_EQ(plot_by_id(d, "all-position_error")["traces"][1]["ref"]["plot"], "v1-position-error");
  // An unknown preset is drawn generic and said so.
  const std::string notes = d["notes"].dump();
  EXPECT_NE(notes.find("no-such-preset"), std::string::npos) << notes;
}

TEST(ReportContract, ErrorsNameTheFileLineAndKey) {
  const fs::path dir = fresh_dir("errors");
  write(dir / "summary.json", kFlySummary);
  write(dir / "log.csv", "t,x,y,z\n0,0,0,1\n0.01,abc,0,1\n");
  std::string e = error_of([&] { data_of(dir); });
  EXPECT_NE(e.find("log.csv:3: x:"), std::string::npos) << e;

  write(dir / "log.csv", "t,x,y,z\n0,0,0,1\n");
  write(dir / "summary.json", R"({"criteria": [{"name": "c"}]})");
  e = error_of([&] { data_of(dir); });
  EXPECT_NE(e.find("criteria[0].passed"), std::string::npos) << e;

  write(dir / "summary.json", "{\n  \"vehicle\": \"crazyflie\",\n  oops\n}");
  e = error_of([&] { data_of(dir); });
  EXPECT_NE(e.find("summary.json:3: file: not JSON"), std::string::npos) << e;

  write(dir / "summary.json", kFlySummary);
  write(dir / "world.json",
        R"({"windows": [{"center": [0,0,0], "normal": [1,0,0], "long_axis": [0,1,0],
    "long_side": 0.1, "short_side": 0.2}]})");
  e = error_of([&] { data_of(dir); });
  EXPECT_NE(e.find("windows[0].short_side"), std::string::npos) << e;

  write(dir / "world.json", R"({"boxes": [{"min": [0,0,0], "max": [1,0,1]}]})");
  e = error_of([&] { data_of(dir); });
  EXPECT_NE(e.find("boxes[0].max"), std::string::npos) << e;

  fs::remove(dir / "world.json");
  write(dir / "summary.json", R"({"kind": "run", "vehicles": [{"name": "a", "log": "log.csv"}],
    "contacts": [{"time": 1, "vehicles": ["a", "zed"]}]})");
  e = error_of([&] { data_of(dir); });
  EXPECT_NE(e.find("contacts[0].vehicles[1]"), std::string::npos) << e;

  const fs::path empty = fresh_dir("empty");
  e = error_of([&] { data_of(empty); });
  EXPECT_NE(e.find("nothing to report"), std::string::npos) << e;
}

TEST(ReportContract, BasinKeepsEveryCounterExample) {
  const fs::path dir = fresh_dir("basin");
  std::string csv = "angle,omega_norm,guaranteed,converged\n";
  for (int i = 0; i < 3000; ++i) {
    const bool counter = i % 500 == 0;  // guaranteed, yet not converged
    csv += std::to_string(0.001 * i) + "," + std::to_string(0.005 * i) + "," +
           (counter || i % 3 == 0 ? "1" : "0") + "," + (counter ? "0" : "1") + "\n";
  }
  write(dir / "trials.csv", csv);
  write(dir / "summary.json", R"({"vehicle": "crazyflie", "controller": "geometric", "trials": 3000,
    "fraction_by_angle": [{"lower": 0, "upper": 1, "trials": 10, "converged": 5, "fraction": 0.5}],
    "guarantee_boundary": {"angle": [0, 1], "tracking_omega": [3, 2], "attitude_omega": [4, 3]}})");
  io::ReportOptions o;
  o.max_scatter = 100;
  const json d = data_of(dir, o);
  EXPECT_EQ(d["kind"], "basin");
  const json& trials = plot_by_id(d, "basin-trials");
  std::size_t shown_counter = 0, shown_converged = 0;
  for (const auto& t : trials["traces"]) {
    const std::string name = t["name"];
    if (name.rfind("guaranteed but failed", 0) == 0) shown_counter = t["x"].size();
    if (name.rfind("converged", 0) == 0) shown_converged = t["x"].size();
  }
  EXPECT_EQ(shown_counter, 6u);
  EXPECT_EQ(shown_converged, 100u);
  EXPECT_EQ(plot_by_id(d, "basin-by-angle")["traces"][0]["y"][0], 0.5);
}

TEST(ReportPage, InlinesTheDataOnceAndItReadsBack) {
  if (!io::report_bundle_available()) {
    GTEST_SKIP() << io::report_bundle_missing_message();
  }
  const std::string data = json({{"kind", "fly"}, {"title", "a </script> b"}}).dump();
  const std::string page = io::report_html(data);
  const std::string open = "<script type=\"application/json\" id=\"ff-data\">";
  const auto at = page.find(open);
  ASSERT_NE(at, std::string::npos);
  const auto end = page.find("</script>", at);
  EXPECT_EQ(json::parse(page.substr(at + open.size(), end - at - open.size())), json::parse(data));
  // Nothing to fetch: no external script or stylesheet (the browser test also refuses any
  // request other than the file itself).
  EXPECT_EQ(page.find("<script src"), std::string::npos);
  EXPECT_EQ(page.find("<link"), std::string::npos);
  EXPECT_EQ(page.find("src=\"http"), std::string::npos);
}

TEST(ReportPage, WriteReportIsAtomicAndTheCliNamesBadInput) {
  const fs::path dir = fresh_dir("write");
  write(dir / "log.csv", fly_log(50, 10));
  write(dir / "summary.json", kFlySummary);
  if (!io::report_bundle_available()) {
    EXPECT_THROW(io::write_report(dir), std::runtime_error);
    GTEST_SKIP() << io::report_bundle_missing_message();
  }
  const fs::path out = io::write_report(dir);
  EXPECT_EQ(out, dir / "report.html");
  for (const auto& e : fs::directory_iterator(dir)) {
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
  }
  const auto bad = flatflight::testing::run_cli("report " + (dir / "nope").string());
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.output.find("no such folder"), std::string::npos) << bad.output;
  const auto kind = flatflight::testing::run_cli("report " + dir.string() + " --kind bogus");
  EXPECT_EQ(kind.exit_code, 2);
  EXPECT_NE(kind.output.find("--kind"), std::string::npos) << kind.output;
  const auto ok = flatflight::testing::run_cli("report " + dir.string());
  EXPECT_EQ(ok.exit_code, 0) << ok.output;
  EXPECT_NE(ok.output.find("report: " + (dir / "report.html").string()), std::string::npos);
}

}  // namespace
