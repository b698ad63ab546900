// write_file_atomically's policy for what is already there (links followed, permissions kept,
// read-only and non-regular files refused, hard links separated), its bounded temporary names,
// and refuse_output_over_inputs. What a kill at each step leaves is in
// tests/hardening/test_commit_kill.cpp and test_nothing_lost.cpp.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "../support/expect_error.hpp"
#include "../support/files.hpp"
#include "../support/run_cli.hpp"
#include "flatflight/error.hpp"
#include "flatflight/io/atomic_file.hpp"

namespace {

namespace fs = std::filesystem;
namespace io = flatflight::io;
using flatflight::testing::slurp;
const auto refusal = [](auto&& f) { return flatflight::testing::input_error(f); };

fs::path fresh(const std::string& name) {
  return flatflight::testing::fresh_folder("atomic_" + name);
}

std::vector<std::string> names(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

// A 255-byte name is valid; a temporary named after it ("." + name + ".tmp...") would not be.
TEST(AtomicFile, LongestValidNameIsWritten) {
  const fs::path dir = fresh("long");
  const fs::path p = dir / std::string(255, 'n');
  io::write_file_atomically(p, "one");
  io::write_file_atomically(p, "two");
  EXPECT_EQ(slurp(p), "two");
  EXPECT_EQ(names(dir), std::vector<std::string>{std::string(255, 'n')});
  fs::remove_all(dir);
}

TEST(AtomicFile, FollowsLinksAndKeepsThem) {
  const fs::path dir = fresh("links");
  io::write_file_atomically(dir / "target", "old");
  fs::create_symlink("target", dir / "link");
  fs::create_symlink("link", dir / "chain");
  io::write_file_atomically(dir / "chain", "new");
  EXPECT_TRUE(fs::is_symlink(dir / "link"));
  EXPECT_TRUE(fs::is_symlink(dir / "chain"));
  EXPECT_EQ(slurp(dir / "target"), "new");
  // A dangling link: the file it names is created, as writing through it would.
  fs::create_symlink("later", dir / "dangling");
  io::write_file_atomically(dir / "dangling", "made");
  EXPECT_TRUE(fs::is_symlink(dir / "dangling"));
  EXPECT_EQ(slurp(dir / "later"), "made");
  fs::create_symlink("loop", dir / "loop");
  EXPECT_NE(refusal([&] {
              io::write_file_atomically(dir / "loop", "x");
            }).find("too many levels of symbolic links"),
            std::string::npos);
  fs::remove_all(dir);
}

TEST(AtomicFile, KeepsPermissionsAndRefusesReadOnlyAndNonRegularFiles) {
  const fs::path dir = fresh("perms");
  const fs::path p = dir / "f";
  io::write_file_atomically(p, "a");
  for (const auto mode : {fs::perms(0600), fs::perms(0640), fs::perms(0664), fs::perms(0700)}) {
    fs::permissions(p, mode);
    io::write_file_atomically(p, "b");
    EXPECT_EQ(fs::status(p).permissions() & fs::perms::mask, mode);
  }
  // No write bit at all: refused (even to root, who could open it), the file unchanged.
  fs::permissions(p, fs::perms(0444));
  EXPECT_EQ(refusal([&] { io::write_file_atomically(p, "c"); }),
            p.string() + ": file: is read-only: refusing to replace it");
  EXPECT_EQ(slurp(p), "b");
  fs::permissions(p, fs::perms(0644));
  fs::create_directory(dir / "d");
  EXPECT_EQ(refusal([&] { io::write_file_atomically(dir / "d", "c"); }),
            (dir / "d").string() + ": file: is a directory, not a file");
  ASSERT_EQ(::mkfifo((dir / "fifo").c_str(), 0644), 0);
  EXPECT_NE(
      refusal([&] { io::write_file_atomically(dir / "fifo", "c"); }).find("is not a regular file"),
      std::string::npos);
  EXPECT_NE(refusal([&] {
              io::write_file_atomically(dir.string() + "/", "c");
            }).find("does not name a file"),
            std::string::npos);
  EXPECT_THROW(io::write_file_atomically(dir / "missing" / "f", "c"), std::runtime_error);
  EXPECT_EQ(names(dir), (std::vector<std::string>{"d", "f", "fifo"}));  // no temporaries
  fs::remove_all(dir);
}

// The documented exception: a hard-linked file gets a new file under this name only.
TEST(AtomicFile, HardLinksAreSeparated) {
  const fs::path dir = fresh("hard");
  io::write_file_atomically(dir / "a", "old");
  fs::create_hard_link(dir / "a", dir / "b");
  io::write_file_atomically(dir / "a", "new");
  EXPECT_EQ(slurp(dir / "a"), "new");
  EXPECT_EQ(slurp(dir / "b"), "old");
  fs::remove_all(dir);
}

// The same file however it is spelled: another path, a link, a hard link.
TEST(AtomicFile, RefusesAnOutputThatIsAnInput) {
  const fs::path dir = fresh("inputs");
  const fs::path w = dir / "w.yaml";
  io::write_file_atomically(w, "waypoints");
  fs::create_symlink("w.yaml", dir / "link.yaml");
  fs::create_hard_link(w, dir / "hard.yaml");
  fs::create_directory(dir / "sub");
  const std::vector<fs::path> inputs = {dir / "other.yaml", w};
  for (const fs::path& out :
       {w, dir / "link.yaml", dir / "hard.yaml", dir / "sub" / ".." / "w.yaml"}) {
    EXPECT_EQ(refusal([&] { io::refuse_output_over_inputs(out, inputs, "--out"); }),
              "--out: '" + out.string() + "' is the input file '" + w.string() +
                  "': refusing to overwrite an input (choose another output)");
  }
  io::write_file_atomically(dir / "other.json", "x");
  io::refuse_output_over_inputs(dir / "other.json", inputs);  // a different file
  io::refuse_output_over_inputs(dir / "new.json", inputs);    // not there yet
  EXPECT_EQ(slurp(w), "waypoints");
  fs::remove_all(dir);
}
