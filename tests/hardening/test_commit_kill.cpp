// A writer SIGKILLed at every step of a commit (io::OutputSet, io::write_file_atomically)
// leaves the previous outputs whole or the new ones whole, never a mix; the next writer for
// the same target removes what the killed one left. The steps are the library's own commit
// stages (src/io/file_commit.hpp): a forked child installs a hook that kills it at the n-th
// time a stage is reached, with RENAME_EXCHANGE and with the two-rename fallback.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "../../src/io/file_commit.hpp"
#include "../support/files.hpp"
#include "../support/run_cli.hpp"
#include "flatflight/io/atomic_file.hpp"
#include "flatflight/io/output_set.hpp"

namespace flatflight::hardening {
namespace {

namespace fs = std::filesystem;
using io::detail::CommitStage;
using Files = std::map<std::string, std::string>;

CommitStage g_kill_at;
int g_kill_nth = 1;
int g_seen = 0;

void kill_hook(CommitStage stage) {
  if (stage == g_kill_at && ++g_seen == g_kill_nth) ::raise(SIGKILL);
}

fs::path fresh(const std::string& name) {
  return testing::fresh_folder("kill_" + name);
}

using testing::slurp;

Files set_files(const fs::path& dir) {
  Files out;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string n = e.path().filename().string();
    if (n != io::kOutputSetManifest) out[n] = e.is_directory() ? "<dir>" : slurp(e.path());
  }
  return out;
}

std::vector<std::string> leftovers(const fs::path& parent) {
  return testing::temporaries(parent);
}

void commit_set(const fs::path& dir, const Files& files) {
  std::vector<std::string> names;
  for (const auto& [n, t] : files) names.push_back(n);
  io::OutputSet set(dir, names);
  for (const auto& [n, t] : files) set.add(n, t);
  set.commit();
}

// Runs f in a child killed at the n-th `stage`; true when it was killed (false: it finished).
template <class F>
bool killed_at(CommitStage stage, int nth, bool no_exchange, F&& f) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    g_kill_at = stage;
    g_kill_nth = nth;
    g_seen = 0;
    io::detail::set_exchange_unsupported(no_exchange);
    io::detail::set_commit_hook(kill_hook);
    try {
      f();
    } catch (...) {
      ::_exit(3);
    }
    ::_exit(0);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  EXPECT_TRUE(WIFSIGNALED(status) || (WIFEXITED(status) && WEXITSTATUS(status) == 0)) << status;
  return WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL;
}

struct Kill {
  CommitStage stage;
  int nth;
};

// Every stage of an OutputSet commit, the repeated ones at their first and last time.
const Kill kSetKills[] = {
    {CommitStage::kStagingCreated, 1},
    {CommitStage::kFileAdded, 1},
    {CommitStage::kFileAdded, 3},
    {CommitStage::kManifestWritten, 1},
    {CommitStage::kMarkedComplete, 1},
    {CommitStage::kOldMovedAside, 1},
    {CommitStage::kSwapped, 1},
    {CommitStage::kOldRenamed, 1},
    {CommitStage::kOldPartlyRemoved, 1},
    {CommitStage::kOldPartlyRemoved, 3},
    {CommitStage::kDone, 1},
};

}  // namespace

TEST(CommitKill, OutputSetKilledAtEveryStageLeavesOneWholeSet) {
  const Files old_set = {{"trajectory.json", "old T"}, {"log.csv", "old L"}, {"stale.txt", "s"}};
  const Files new_set = {{"trajectory.json", "new T"}, {"log.csv", "new L"}, {"summary.json", "S"}};
  int kills = 0;
  for (const bool no_exchange : {false, true}) {
    for (const bool earlier : {true, false}) {
      for (const Kill& k : kSetKills) {
        const std::string what = std::string(no_exchange ? "fallback" : "exchange") +
                                 (earlier ? ", over a set" : ", new folder") + ", killed at " +
                                 "stage " + std::to_string(static_cast<int>(k.stage)) + " #" +
                                 std::to_string(k.nth);
        const fs::path dir = fresh("set");
        const fs::path run = dir / "run";
        if (earlier) commit_set(run, old_set);
        const bool killed =
            killed_at(k.stage, k.nth, no_exchange, [&] { commit_set(run, new_set); });
        kills += killed;
        // Right after the kill: the old set whole or the new set whole. The one exception is
        // the fallback's window between its two renames, where the folder is missing.
        const bool in_window = no_exchange && earlier && k.stage == CommitStage::kOldMovedAside;
        if (fs::exists(run)) {
          const Files now = set_files(run);
          EXPECT_TRUE(now == new_set || (earlier && now == old_set)) << what;
        } else {
          EXPECT_TRUE(in_window || (!earlier && killed)) << what;
        }
        // The next run for the folder cleans up (and rolls a complete new set forward).
        { io::OutputSet next(run, {"trajectory.json", "log.csv", "summary.json"}); }
        EXPECT_TRUE(leftovers(dir).empty()) << what << ": " << leftovers(dir).front();
        if (in_window && killed) {
          EXPECT_EQ(set_files(run), new_set) << what;
        } else if (fs::exists(run)) {
          const Files now = set_files(run);
          EXPECT_TRUE(now == new_set || (earlier && now == old_set)) << what;
        }
        fs::remove_all(dir);
      }
    }
  }
  // Over an earlier set every stage is reached but the other mode's own one (10 of 11); in a
  // new folder there is nothing to move aside, rename or remove (7 of 11): 2 x (10 + 7).
  EXPECT_EQ(kills, 34);
}

TEST(CommitKill, SingleFileKilledAtEveryStageLeavesOneWholeFile) {
  const std::string old_text(100000, 'o'), new_text(200000, 'n');
  for (const CommitStage stage : {CommitStage::kFileTemporaryCreated,
                                  CommitStage::kFileTemporaryWritten, CommitStage::kFileRenamed}) {
    for (const bool earlier : {true, false}) {
      const fs::path dir = fresh("file");
      const fs::path out = dir / "log.csv";
      if (earlier) io::write_file_atomically(out, old_text);
      ASSERT_TRUE(killed_at(stage, 1, false, [&] { io::write_file_atomically(out, new_text); }));
      const bool renamed = stage == CommitStage::kFileRenamed;
      if (renamed) {
        EXPECT_EQ(slurp(out), new_text);
      } else if (earlier) {
        EXPECT_EQ(slurp(out), old_text);
      } else {
        EXPECT_FALSE(fs::exists(out));
      }
      EXPECT_EQ(leftovers(dir).size(), renamed ? 0u : 1u);
      // Another target in the folder leaves the leftover alone; the same target removes it.
      io::write_file_atomically(dir / "other.csv", "x");
      EXPECT_EQ(leftovers(dir).size(), renamed ? 0u : 1u);
      io::write_file_atomically(out, "again");
      EXPECT_TRUE(leftovers(dir).empty());
      EXPECT_EQ(slurp(out), "again");
      fs::remove_all(dir);
    }
  }
}

// Without RENAME_EXCHANGE the commit still replaces the set (two renames).
TEST(CommitKill, FallbackReplacesTheSet) {
  const fs::path dir = fresh("fallback");
  commit_set(dir / "run", {{"a", "1"}, {"b", "2"}});
  io::detail::set_exchange_unsupported(true);
  commit_set(dir / "run", {{"a", "3"}});
  io::detail::set_exchange_unsupported(false);
  EXPECT_EQ(set_files(dir / "run"), (Files{{"a", "3"}}));
  EXPECT_TRUE(leftovers(dir).empty());
  fs::remove_all(dir);
}

}  // namespace flatflight::hardening
