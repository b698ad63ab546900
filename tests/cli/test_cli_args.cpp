// The command-line layer shared by the commands (apps/flatflight/args.cpp, on CLI11): every
// option's default in --help, usage lines that mark only the required options, one error line
// naming the option, and echoed input cut to 40 bytes.
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>
#include <string>

#include "../support/run_cli.hpp"

namespace {

using flatflight::testing::run_cli;

const char* const kCommands[] = {"fly", "run", "sim", "flat", "plan", "basin", "report"};

TEST(CliArgs, HelpShowsEveryDefaultAndTheUsageMarksOnlyRequiredOptions) {
  for (const char* command : kCommands) {
    for (const char* flag : {" --help", " -h"}) {
      const auto r = run_cli(std::string(command) + flag);
      EXPECT_EQ(r.exit_code, 0) << command;
      ASSERT_EQ(r.output.rfind(std::string("Usage: flatflight ") + command, 0), 0u) << r.output;
      std::string usage = r.output.substr(0, r.output.find('\n'));
      // "(WAYPOINTS | --trajectory FILE)": alternatives, neither required alone.
      if (const auto open = usage.find('('); open != std::string::npos) {
        usage.erase(open, usage.find(')') - open + 1);
      }
      std::istringstream lines(r.output.substr(r.output.find("Options:\n") + 9));
      std::string line;
      int options = 0;
      while (std::getline(lines, line)) {
        if (line.rfind("  --help", 0) == 0) continue;
        ++options;
        const std::string name = line.substr(2, line.find(' ', 2) - 2);
        const bool required = line.find("(required)") != std::string::npos ||
                              line.find("; required)") != std::string::npos;
        const bool defaulted = line.find("default ") != std::string::npos;
        EXPECT_TRUE(required != defaulted) << command << ": " << line;
        // The usage line names the required options and none of the defaulted ones.
        EXPECT_EQ(usage.find(" " + name + " ") != std::string::npos, required)
            << command << ": " << name << " in " << usage;
      }
      EXPECT_GT(options, 1) << command;
    }
  }
  const auto basin = run_cli("basin --help");
  EXPECT_NE(basin.output.find("Usage: flatflight basin --vehicle PRESET --controller NAME --out "
                              "DIR [OPTIONS]\n"),
            std::string::npos)
      << basin.output;
  EXPECT_NE(basin.output.find("--trials N         number of trials (range [1, 1e+07]; default "
                              "1000)"),
            std::string::npos)
      << basin.output;
  const auto fly = run_cli("fly --help");
  EXPECT_NE(fly.output.find("(range [0.001, 100000]; default 500)"), std::string::npos);
  EXPECT_NE(fly.output.find("--no-feed-forward"), std::string::npos);
}

void expect_error(const std::string& args, int code, const std::string& message) {
  const auto r = run_cli(args);
  EXPECT_EQ(r.exit_code, code) << args << "\n" << r.output;
  EXPECT_EQ(r.output, message + "\n") << args;
}

TEST(CliArgs, FlagsValuesAndTokensAreRefusedNamingTheOption) {
  expect_error("run x.yaml --out d --quiet=1", 2, "flatflight run: error: --quiet takes no value");
  expect_error("run x.yaml --out d --quiet --quiet", 2,
               "flatflight run: error: --quiet given twice");
  expect_error("sim --vehicle crazyflie --duration= 1", 2,
               "flatflight sim: error: --duration needs a value");
  expect_error("sim --duration 1e3x", 2,
               "flatflight sim: error: --duration: expected a number, got '1e3x'");
  expect_error("basin --vehicle plus --controller hover --out d --trials 1.5", 2,
               "flatflight basin: error: --trials: expected an integer, got '1.5'");
  expect_error("basin --vehicle plus --controller hover --out d --threads 2000", 2,
               "flatflight basin: error: --threads: must be in [0, 1024], got 2000");
  expect_error("plan w.csv --out x.json --max-pieces 0", 2,
               "flatflight plan: error: --max-pieces: must be in [1, 1e+06], got 0");
  expect_error("sim -x", 2, "flatflight sim: error: unknown option -x (see --help)");
  // The first mistake on the line: an unknown option before a missing required one.
  expect_error("basin --bogus=3", 2,
               "flatflight basin: error: unknown option --bogus (see --help)");
}

// --quiet: accepted by every command that can draw a progress bar (none is drawn here: standard
// error is a pipe).
TEST(CliArgs, QuietIsAcceptedWhereAProgressBarCanBeDrawn) {
  const std::string out = ::testing::TempDir() + "/flatflight_cli_args_quiet";
  const auto sim = run_cli(
      "sim --vehicle crazyflie --rotor-speeds 1,1,1,1 --duration 0.1 --quiet "
      "--out " +
      out + ".csv");
  EXPECT_EQ(sim.exit_code, 0) << sim.output;
  EXPECT_EQ(sim.output.find('\r'), std::string::npos);
  const auto flat = run_cli("flat --reference circle --vehicle crazyflie --rate 10 --quiet --out " +
                            out + ".csv");
  EXPECT_NE(flat.output.find("wrote"), std::string::npos) << flat.output;
  const auto basin = run_cli(
      "basin --vehicle crazyflie --controller hover --trials 2 --duration "
      "1 --quiet --out " +
      out);
  EXPECT_EQ(basin.exit_code, 0) << basin.output;
  std::filesystem::remove_all(out);
  std::filesystem::remove(out + ".csv");
}

TEST(CliArgs, LongTokensAreCutInTheMessage) {
  const std::string digits(100000, '1');
  const auto number = run_cli("sim --duration 1" + digits + "x");
  EXPECT_EQ(number.exit_code, 2);
  EXPECT_EQ(number.output, "flatflight sim: error: --duration: expected a number, got '1" +
                               digits.substr(0, 39) + "...' (100002 bytes)\n");
  const auto option = run_cli("sim --" + digits);
  EXPECT_EQ(option.exit_code, 2);
  EXPECT_EQ(option.output, "flatflight sim: error: unknown option '--" + digits.substr(0, 38) +
                               "...' (100002 bytes) (see --help)\n");
  const auto positional = run_cli("sim " + digits);
  EXPECT_EQ(positional.exit_code, 2);
  EXPECT_EQ(positional.output, "flatflight sim: error: unexpected argument '" +
                                   digits.substr(0, 40) + "...' (100000 bytes)\n");
}

}  // namespace
