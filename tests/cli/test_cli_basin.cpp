// flatflight basin: the files it writes, their columns and counts, and its refusals.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;

int run(const std::string& args) {
  const std::string cmd = std::string(FLATFLIGHT_CLI) + " basin " + args + " >/dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("flatflight_test_basin_" + name);
  fs::remove_all(d);
  return d;
}

TEST(CliBasin, WritesTrialsAndSummary) {
  const fs::path out = fresh_dir("ok");
  ASSERT_EQ(run("--vehicle hummingbird --controller geometric --trials 6 --seed 3 --duration 2 "
                "--out " +
                out.string()),
            0);
  std::ifstream csv(out / "trials.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("angle,omega_norm,guaranteed,converged", 0), 0u) << header;
  int rows = 0;
  long converged = 0;
  for (std::string line; std::getline(csv, line);) {
    ++rows;
    std::stringstream ss(line);
    std::string field;
    for (int i = 0; i < 4; ++i) std::getline(ss, field, ',');
    converged += std::stol(field);
  }
  EXPECT_EQ(rows, 6);
  std::ifstream js(out / "summary.json");
  const nlohmann::json j = nlohmann::json::parse(js);
  EXPECT_EQ(j["trials"], 6);
  EXPECT_EQ(j["converged"], converged);
  EXPECT_TRUE(j.contains("counterexamples"));
  EXPECT_TRUE(j.contains("gains"));
  EXPECT_NEAR(j["lambda_min_J"].get<double>(), 2.32e-3, 1e-12);
  // Same seed, same answer.
  const fs::path again = fresh_dir("again");
  ASSERT_EQ(run("--vehicle hummingbird --controller geometric --trials 6 --seed 3 --duration 2 "
                "--threads 1 --out " +
                again.string()),
            0);
  std::ifstream a(out / "trials.csv"), b(again / "trials.csv");
  std::stringstream sa, sb;
  sa << a.rdbuf();
  sb << b.rdbuf();
  EXPECT_EQ(sa.str(), sb.str());
}

TEST(CliBasin, ScalesTheVehicleAndItsGains) {
  const fs::path out = fresh_dir("scaled");
  ASSERT_EQ(run("--vehicle hummingbird --controller geometric --trials 3 --duration 1 "
                "--scale 0.5 --similar-run --ideal-rotors --out " +
                out.string()),
            0);
  std::ifstream js(out / "summary.json");
  const nlohmann::json j = nlohmann::json::parse(js);
  EXPECT_EQ(j["scale"], 0.5);
  EXPECT_TRUE(j["ideal_rotors"].get<bool>());
  EXPECT_NEAR(j["tip_to_tip"].get<double>(), 0.5 * (2.0 * 0.17 + 0.2032), 1e-12);
  EXPECT_NEAR(j["lambda_min_J"].get<double>(), 2.32e-3 / 32.0, 1e-15);
  EXPECT_NEAR(j["gains"]["attitude"][0].get<double>(), 800.0, 1e-12);  // K_R / S
  EXPECT_NEAR(j["options"]["duration"].get<double>(), 1.0, 0.0);       // given, so not scaled
}

TEST(CliBasin, RefusesBadInputAndWritesNothing) {
  const fs::path out = fresh_dir("bad");
  EXPECT_EQ(run("--vehicle nosuch --controller geometric --trials 2 --out " + out.string()), 1);
  EXPECT_EQ(run("--vehicle plus --controller pid --trials 2 --out " + out.string()), 1);
  // A value out of its range is usage (docs/errors.md): exit 2, like a malformed one.
  EXPECT_EQ(run("--vehicle plus --controller hover --trials 0 --out " + out.string()), 2);
  EXPECT_EQ(run("--vehicle plus --controller hover --trials x --out " + out.string()), 2);
  EXPECT_EQ(run("--vehicle plus --controller hover --bogus 1 --out " + out.string()), 2);
  EXPECT_EQ(run("--vehicle plus --controller hover --scale -1 --out " + out.string()), 2);
  EXPECT_FALSE(fs::exists(out / "trials.csv"));
  EXPECT_FALSE(fs::exists(out / "summary.json"));
}

}  // namespace
