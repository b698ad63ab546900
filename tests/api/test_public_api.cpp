// The public API as a whole: one include brings in every public header, the README's C++
// example is the file the install test builds, and every controller is a Controller.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "flatflight/flatflight.hpp"

namespace flatflight {
namespace {

namespace fs = std::filesystem;
const fs::path kSource = FLATFLIGHT_SOURCE_DIR;

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

static_assert(control::Controller<control::GeometricController>);
static_assert(control::Controller<control::HoverController>);
static_assert(control::Controller<control::AttitudeController>);
static_assert(control::Controller<control::RotorSpeedHold>);
static_assert(control::Controller<control::AnyController>);
static_assert(control::Controller<control::MotorLagCompensated<control::GeometricController>>);
static_assert(!control::Controller<control::Sequencer>);  // stateful: what an agent runs instead

TEST(PublicApi, TheEntryHeaderIncludesEveryPublicHeader) {
  const std::string entry = slurp(kSource / "include/flatflight/flatflight.hpp");
  int headers = 0;
  for (const auto& e : fs::recursive_directory_iterator(kSource / "include/flatflight")) {
    if (e.path().extension() != ".hpp" || e.path().filename() == "flatflight.hpp") continue;
    const std::string name = fs::relative(e.path(), kSource / "include").generic_string();
    EXPECT_NE(entry.find("#include \"" + name + "\""), std::string::npos) << name;
    ++headers;
  }
  EXPECT_GT(headers, 30);
}

TEST(PublicApi, TheReadmeExampleIsTheInstalledExample) {
  const std::string readme = slurp(kSource / "README.md");
  const std::string example = slurp(kSource / "examples/cpp/main_job.cpp");
  ASSERT_FALSE(example.empty());
  EXPECT_NE(readme.find("```cpp\n" + example + "```\n"), std::string::npos)
      << "README.md must show examples/cpp/main_job.cpp verbatim in a ```cpp block";
  const std::string install = slurp(kSource / "tests/install/run_install_test.cmake");
  EXPECT_NE(install.find("examples/cpp/main_job.cpp"), std::string::npos);
}

// The defaults are defined once: the flight settings, the simulator and the Python module's
// arguments all take them from the same constants.
TEST(PublicApi, FlightDefaultsAreTheSimulatorDefaults) {
  const sim::FlightSettings s;
  const sim::Options o;
  const model::Vehicle v = model::preset("crazyflie");
  const sim::Agent a = sim::open_loop_agent(v, model::hover_state(v), v.hover_rotor_speeds());
  EXPECT_EQ(s.control_rate, a.control_rate);
  EXPECT_EQ(s.physics_dt, o.physics_dt);
  EXPECT_EQ(s.log_rate, o.log_rate);
  EXPECT_EQ(s.control_rate, 500.0);
  EXPECT_EQ(s.physics_dt, 5e-4);
}

// AnyController is the controller it holds: same command, and copies share it.
TEST(PublicApi, AnyControllerForwardsToItsController) {
  const model::Vehicle v = model::preset("crazyflie");
  const control::GeometricController geo(v);
  const control::AnyController any = geo;
  const control::AnyController copy = any;
  model::State s = model::hover_state(v, Eigen::Vector3d(0.1, -0.2, 0.3));
  s.omega_B = Eigen::Vector3d(0.3, -0.1, 0.2);
  control::Reference r = control::Reference::hover(Eigen::Vector3d(1, 0, 1), 0.4);
  r.flat.jerk = Eigen::Vector3d(0.5, 0.1, -0.2);
  const model::Command a = geo.compute(s, r), b = copy.compute(s, r);
  EXPECT_EQ(a.thrust, b.thrust);
  EXPECT_EQ(a.moment_B, b.moment_B);
  EXPECT_FALSE(static_cast<bool>(control::AnyController{}));
}

}  // namespace
}  // namespace flatflight
