// io::OutputSet: a folder of outputs replaced as one set, refused when replacing it would lose
// something (files that are not a previous set's, an input inside it), its staging beside it
// short-named and cleaned up. What a kill at each step leaves is in
// tests/hardening/test_commit_kill.cpp.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "../support/expect_error.hpp"
#include "../support/files.hpp"
#include "../support/run_cli.hpp"
#include "flatflight/error.hpp"
#include "flatflight/io/output_set.hpp"

namespace {

namespace fs = std::filesystem;
namespace io = flatflight::io;
using flatflight::InputError;
using flatflight::testing::slurp;
using Files = std::map<std::string, std::string>;

fs::path fresh(const std::string& name) {
  return flatflight::testing::fresh_folder("set_" + name);
}

void put(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

// Every entry of a folder (hidden ones included) and its contents; folders as "<dir>".
Files contents(const fs::path& dir) {
  Files out;
  for (const auto& e : fs::directory_iterator(dir)) {
    out[e.path().filename().string()] = e.is_directory() ? "<dir>" : slurp(e.path());
  }
  return out;
}

// The set's own files (the manifest left out).
Files set_files(const fs::path& dir) {
  Files f = contents(dir);
  f.erase(io::kOutputSetManifest);
  return f;
}

std::vector<std::string> leftovers(const fs::path& parent) {
  return flatflight::testing::temporaries(parent);
}

void commit_set(const fs::path& dir, const Files& files, const io::OutputSetOptions& o = {}) {
  std::vector<std::string> names;
  for (const auto& [n, t] : files) names.push_back(n);
  io::OutputSet set(dir, names, o);
  for (const auto& [n, t] : files) set.add(n, t);
  set.commit();
}

template <class F>
std::string refusal(F&& f) {
  return flatflight::testing::input_error(f);
}

}  // namespace

TEST(OutputSet, CreatesTheFolderWithItsFilesAndAManifest) {
  const fs::path dir = fresh("create");
  const fs::path run = dir / "run";
  {
    io::OutputSet set(run, {"a.txt", "b.csv"});
    set.add("a.txt", "A");
    set.add("b.csv", "B\n");
    EXPECT_FALSE(fs::exists(run));  // nothing under the final name before commit
    EXPECT_EQ(leftovers(dir).size(), 1u);
    set.commit();
    EXPECT_TRUE(set.committed());
    EXPECT_EQ(set.path("a.txt"), run / "a.txt");
  }
  EXPECT_EQ(set_files(run), (Files{{"a.txt", "A"}, {"b.csv", "B\n"}}));
  const auto manifest = nlohmann::json::parse(slurp(run / io::kOutputSetManifest));
  EXPECT_EQ(manifest["format"], "flatflight-output-set");
  EXPECT_EQ(manifest["files"], nlohmann::json({"a.txt", "b.csv"}));
  EXPECT_TRUE(leftovers(dir).empty());
  fs::remove_all(dir);
}

TEST(OutputSet, ReplacesThePreviousSetWhole) {
  const fs::path dir = fresh("replace");
  const fs::path run = dir / "run";
  commit_set(run, {{"trajectory.json", "old T"}, {"summary.json", "old S"}, {"extra.csv", "x"}});
  commit_set(run, {{"trajectory.json", "new T"}, {"summary.json", "new S"}});
  // Nothing of the old set is left beside the new one (no stale extra.csv).
  EXPECT_EQ(set_files(run), (Files{{"trajectory.json", "new T"}, {"summary.json", "new S"}}));
  EXPECT_TRUE(leftovers(dir).empty());
  fs::remove_all(dir);
}

TEST(OutputSet, NotCommittedLeavesThePreviousSetAndNothingElse) {
  const fs::path dir = fresh("uncommitted");
  const fs::path run = dir / "run";
  const Files old = {{"a", "1"}, {"b", "2"}};
  commit_set(run, old);
  try {
    io::OutputSet set(run, {"a", "b"});
    set.add("a", "changed");
    throw std::runtime_error("the run fails here");
  } catch (const std::runtime_error&) {
  }
  EXPECT_EQ(set_files(run), old);
  EXPECT_TRUE(leftovers(dir).empty());
  // Parent folders a set created are removed again when it is not committed.
  { io::OutputSet set(dir / "p" / "q" / "run", {"a"}); }
  EXPECT_FALSE(fs::exists(dir / "p"));
  commit_set(dir / "p" / "q" / "run", {{"a", "x"}});
  EXPECT_EQ(slurp(dir / "p" / "q" / "run" / "a"), "x");
  fs::remove_all(dir);
}

// Replacing a folder loses what is in it, so anything but a previous set is refused before any
// work: files its manifest does not list, subfolders, a file in place of the folder, "." or
// "/". A folder holding only files this set writes (written before manifests) is replaced.
TEST(OutputSet, RefusesFoldersThatHoldOtherThings) {
  const fs::path dir = fresh("refuse");
  const fs::path run = dir / "run";
  fs::create_directories(run);
  put(run / "notes.txt", "mine");
  put(run / "log.csv", "old");
  const std::string shown = "'" + run.string() + "'";
  EXPECT_EQ(refusal([&] { io::OutputSet set(run, {"log.csv"}, {.inputs = {}, .field = "--out"}); }),
            "--out: " + shown +
                " holds 'notes.txt', which is not part of a flatflight output set: the folder is "
                "replaced as a whole (choose a new or empty folder)");
  put(run / "b.txt", "mine");
  EXPECT_NE(refusal([&] { io::OutputSet set(run, {"log.csv"}); }).find("'b.txt' and 1 more"),
            std::string::npos);
  fs::remove(run / "notes.txt");
  fs::remove(run / "b.txt");
  fs::create_directories(run / "sub");
  EXPECT_NE(refusal([&] {
              io::OutputSet set(run, {"log.csv", "sub"});
            }).find("holds 'sub'"),
            std::string::npos);
  fs::remove(run / "sub");
  EXPECT_EQ(contents(run), (Files{{"log.csv", "old"}}));  // nothing touched by the refusals
  commit_set(run, {{"log.csv", "new"}});                  // a pre-manifest folder: replaced
  EXPECT_EQ(set_files(run), (Files{{"log.csv", "new"}}));
  // A set's folder with a file its manifest does not list.
  put(run / "report.html", "added later");
  EXPECT_NE(refusal([&] { io::OutputSet set(run, {"log.csv"}); }).find("holds 'report.html'"),
            std::string::npos);
  put(dir / "file", "x");
  EXPECT_EQ(refusal([&] { io::OutputSet set(dir / "file", {"a"}); }),
            "out: '" + (dir / "file").string() + "' is a file, not a folder");
  EXPECT_NE(refusal([] { io::OutputSet set("/", {"a"}); }).find("cannot be replaced"),
            std::string::npos);
  const fs::path cwd = fs::current_path();
  fs::current_path(dir);  // "." is dir, which holds run/ and file
  EXPECT_NE(refusal([] { io::OutputSet set(".", {"a"}); }).find("holds"), std::string::npos);
  fs::current_path(cwd);
  EXPECT_TRUE(leftovers(dir).empty());
  fs::remove_all(dir);
}

TEST(OutputSet, RefusesAFolderHoldingAnInput) {
  const fs::path dir = fresh("inputs");
  const fs::path run = dir / "run";
  commit_set(run, {{"w.yaml", "waypoints"}});
  fs::create_symlink(run / "w.yaml", dir / "link.yaml");
  for (const fs::path& input : {run / "w.yaml", dir / "link.yaml", dir / "." / "run" / "w.yaml"}) {
    const std::string r =
        refusal([&] { io::OutputSet set(run, {"w.yaml"}, {.inputs = {input}, .field = "out"}); });
    EXPECT_NE(r.find("holds the input '" + input.string() + "'"), std::string::npos) << r;
  }
  put(dir / "elsewhere.yaml", "w");
  io::OutputSet fine(run, {"w.yaml"},
                     {.inputs = {dir / "elsewhere.yaml", dir / "missing"}, .field = "out"});
  fs::remove_all(dir);
}

// The folder changed while the run worked (someone put a file in it): refused at commit, the
// folder left as it is.
TEST(OutputSet, AFolderThatChangedIsRefusedAtCommit) {
  const fs::path dir = fresh("changed");
  const fs::path run = dir / "run";
  commit_set(run, {{"a", "old"}});
  {
    io::OutputSet set(run, {"a"});
    set.add("a", "new");
    put(run / "mine.txt", "x");
    EXPECT_NE(refusal([&] { set.commit(); }).find("holds 'mine.txt'"), std::string::npos);
  }
  EXPECT_EQ(set_files(run), (Files{{"a", "old"}, {"mine.txt", "x"}}));
  EXPECT_TRUE(leftovers(dir).empty());
  fs::remove_all(dir);
}

// The one policy for what is there: a link to a folder is followed (the folder it points to is
// replaced, the link stays); the replaced folder's permission bits are kept; a read-only
// folder is refused.
TEST(OutputSet, FollowsALinkKeepsTheModeAndRefusesReadOnly) {
  const fs::path dir = fresh("policy");
  const fs::path real = dir / "real";
  commit_set(real, {{"a", "1"}});
  fs::permissions(real, fs::perms(0750));
  fs::create_directory_symlink("real", dir / "link");
  commit_set(dir / "link", {{"a", "2"}});
  EXPECT_TRUE(fs::is_symlink(dir / "link"));
  EXPECT_EQ(fs::read_symlink(dir / "link"), "real");
  EXPECT_EQ(set_files(real), (Files{{"a", "2"}}));
  EXPECT_EQ(fs::status(real).permissions() & fs::perms::mask, fs::perms(0750));
  EXPECT_TRUE(leftovers(dir).empty());
  fs::permissions(real, fs::perms(0555));
  EXPECT_NE(refusal([&] { io::OutputSet set(real, {"a"}); }).find("is read-only"),
            std::string::npos);
  fs::permissions(real, fs::perms(0755));
  fs::remove_all(dir);
}

// The staging folder's name is 29 bytes whatever the target's, so a 255-byte name works.
TEST(OutputSet, LongNamesFit) {
  const fs::path dir = fresh("long");
  const std::string name(255, 'r');
  {
    io::OutputSet set(dir / name, {std::string(255, 'f')});
    const auto staging = leftovers(dir);
    ASSERT_EQ(staging.size(), 1u);
    EXPECT_EQ(staging[0].size(), 29u) << staging[0];
    set.add(std::string(255, 'f'), "x");
    set.commit();
  }
  EXPECT_EQ(slurp(dir / name / std::string(255, 'f')), "x");
  commit_set(dir / name, {{"g", "y"}});  // and replaced again
  EXPECT_EQ(set_files(dir / name), (Files{{"g", "y"}}));
  fs::remove_all(dir);
}

// An output set can be handed over (returned from a function that checks the folder early).
TEST(OutputSet, MovesHandOverTheStaging) {
  const fs::path dir = fresh("move");
  const auto open = [&] { return io::OutputSet(dir / "run", {"a"}); };
  io::OutputSet moved = open();
  io::OutputSet again(std::move(moved));
  EXPECT_EQ(leftovers(dir).size(), 1u);
  again.add("a", "x");
  again.commit();
  EXPECT_EQ(slurp(dir / "run" / "a"), "x");
  EXPECT_TRUE(leftovers(dir).empty());
  fs::remove_all(dir);
}

TEST(OutputSet, MisuseIsAProgrammingError) {
  const fs::path dir = fresh("misuse");
  EXPECT_THROW(io::OutputSet(dir / "r", {"a/b"}), std::invalid_argument);
  EXPECT_THROW(io::OutputSet(dir / "r", {"a", "a"}), std::invalid_argument);
  EXPECT_THROW(io::OutputSet(dir / "r", {io::kOutputSetManifest}), std::invalid_argument);
  EXPECT_THROW(io::OutputSet(dir / "r", {".."}), std::invalid_argument);
  {
    io::OutputSet set(dir / "r", {"a", "b"});
    EXPECT_THROW(set.add("c", ""), std::invalid_argument);
    set.add("a", "");
    EXPECT_THROW(set.add("a", ""), std::invalid_argument);
    set.commit();  // b may be held but was not added: the set is a alone
    EXPECT_THROW(set.commit(), std::logic_error);
    EXPECT_THROW(set.add("b", ""), std::logic_error);
  }
  const auto manifest = nlohmann::json::parse(slurp(dir / "r" / io::kOutputSetManifest));
  EXPECT_EQ(manifest["files"], nlohmann::json({"a"}));
  // b, written into the folder after the commit (as a report is), does not stop the next set.
  put(dir / "r" / "b", "report");
  commit_set(dir / "r", {{"a", "2"}, {"b", "3"}});
  EXPECT_EQ(set_files(dir / "r"), (Files{{"a", "2"}, {"b", "3"}}));
  fs::remove_all(dir);
}

// A live run's staging folder is locked: another run for the same folder cleaning leftovers
// does not take it, and both commit whole sets.
TEST(OutputSet, ALiveRunsStagingIsNotTaken) {
  const fs::path dir = fresh("live");
  const fs::path run = dir / "run";
  int ready[2], go[2];
  ASSERT_EQ(::pipe(ready), 0);
  ASSERT_EQ(::pipe(go), 0);
  const pid_t pid = ::fork();
  if (pid == 0) {
    int code = 1;
    try {
      io::OutputSet set(run, {"a"});
      char c = 'r';
      if (::write(ready[1], &c, 1) != 1 || ::read(go[0], &c, 1) != 1) ::_exit(2);
      set.add("a", "child");
      set.commit();
      code = 0;
    } catch (...) {
    }
    ::_exit(code);
  }
  char c = 0;
  ASSERT_EQ(::read(ready[0], &c, 1), 1);
  const auto theirs = leftovers(dir);
  ASSERT_EQ(theirs.size(), 1u);
  { io::OutputSet mine(run, {"a"}); }  // cleans leftovers, and gives up its own staging
  EXPECT_TRUE(fs::exists(dir / theirs[0]));
  ASSERT_EQ(::write(go[1], &c, 1), 1);
  int status = 0;
  ::waitpid(pid, &status, 0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  EXPECT_EQ(set_files(run), (Files{{"a", "child"}}));
  EXPECT_TRUE(leftovers(dir).empty());
  for (int fd : {ready[0], ready[1], go[0], go[1]}) ::close(fd);
  fs::remove_all(dir);
}
