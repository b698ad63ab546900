// Nothing lost: a CLI run SIGKILLed midway leaves no partial file under the
// final name, and the file an earlier run wrote there intact.
//
// To kill it while it writes (not merely while it computes), the test watches the output
// folder with inotify: once the CLI has created its temporary file beside the target
// (io::write_file_atomically: ".ff-<hash>-<random>.part") and put data in it, the process is
// SIGKILLed. A run that renames its file before the kill lands (possible on a fast disk) does
// not count and is retried with a longer log. The next run to the same target removes what
// the killed one left.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/inotify.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "../support/files.hpp"
#include "../support/run_cli.hpp"
#include "flatflight/io/atomic_file.hpp"
#include "flatflight/model/presets.hpp"

namespace flatflight::hardening {
namespace {

namespace fs = std::filesystem;
using flatflight::testing::slurp;

const std::string kEarlier = "t,x\n0,1\n# written by an earlier run; must survive\n";

fs::path fresh_dir(const std::string& name) {
  const fs::path dir =
      fs::path(::testing::TempDir()) / ("flatflight_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// `flatflight sim` hovering for `seconds`, logging at `rate` Hz: ~0.3 kB per row.
std::vector<std::string> long_sim(const fs::path& out, double seconds, double rate = 1000.0) {
  const model::Vehicle v = model::preset("crazyflie");
  std::string speeds;
  for (int i = 0; i < v.rotor_count(); ++i) {
    speeds += (i ? "," : "") + io::format_double(v.hover_rotor_speeds()[i]);
  }
  return {FLATFLIGHT_CLI,   "sim",
          "--vehicle",      "crazyflie",
          "--rotor-speeds", speeds,
          "--duration",     std::to_string(seconds),
          "--rate",         std::to_string(rate),
          "--physics-dt",   "1e-3",
          "--out",          out.string()};
}

// The temporaries of io::write_file_atomically.
bool is_temporary(const std::string& e) {
  return e.rfind(".ff-", 0) == 0 && e.size() > 5 && e.compare(e.size() - 5, 5, ".part") == 0;
}

std::vector<std::string> entries(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

struct KillResult {
  bool caught_writing = false;        // killed while its temporary file existed (before the rename)
  std::uintmax_t temporary_size = 0;  // what the killed run had written
  int signal = 0;
};

// Runs the long sim into dir/name and SIGKILLs it once its temporary file has data in it.
// (A fatal signal interrupts a write() of a regular file, so the temporary is cut short.)
KillResult kill_while_writing(const fs::path& dir, const std::string& name, double seconds) {
  KillResult r;
  const int fd = ::inotify_init1(IN_CLOEXEC | IN_NONBLOCK);
  EXPECT_GE(fd, 0) << std::strerror(errno);
  ::inotify_add_watch(fd, dir.c_str(), IN_CREATE);
  const pid_t pid = testing::spawn_quietly(long_sim(dir / name, seconds));
  fs::path tmp;
  bool exited = false, killed = false;
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::minutes(3);  // safety net
  while (!killed && !exited && std::chrono::steady_clock::now() < give_up) {
    pollfd p{fd, POLLIN, 0};
    if (tmp.empty() && ::poll(&p, 1, 20) > 0) {
      alignas(inotify_event) char buf[4096];
      const ssize_t n = ::read(fd, buf, sizeof buf);
      for (ssize_t off = 0; off < n;) {
        const auto* ev = reinterpret_cast<const inotify_event*>(buf + off);
        if (ev->len > 0 && is_temporary(ev->name)) tmp = dir / ev->name;
        off += static_cast<ssize_t>(sizeof(inotify_event) + ev->len);
      }
    }
    if (!tmp.empty()) {
      std::error_code ec;
      const auto size = fs::file_size(tmp, ec);
      if (ec) {
        tmp.clear();  // renamed already: this run finished its write; let it end
      } else if (size > 0) {
        ::kill(pid, SIGKILL);
        killed = true;
      }
    }
    int status = 0;
    if (!killed && ::waitpid(pid, &status, WNOHANG) == pid) exited = true;
  }
  if (!exited) {
    if (!killed) ::kill(pid, SIGKILL);
    int status = 0;
    ::waitpid(pid, &status, 0);
    if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
  }
  std::error_code ec;
  if (killed && fs::exists(tmp, ec)) {
    r.caught_writing = true;
    r.temporary_size = fs::file_size(tmp, ec);
  }
  ::close(fd);
  return r;
}

// Removes the temporaries a killed run leaves (they never carry the final name).
void remove_temporaries(const fs::path& dir) {
  for (const auto& e : entries(dir)) {
    if (is_temporary(e)) fs::remove(dir / e);
  }
}

TEST(NothingLost, SigkillWhileWritingKeepsTheEarlierFile) {
  const fs::path dir = fresh_dir("kill_writing");
  const std::string name = "log.csv";
  KillResult r;
  double seconds = 0.0;
  for (int attempt = 0; attempt < 5 && !r.caught_writing; ++attempt) {
    io::write_file_atomically(dir / name, kEarlier);
    remove_temporaries(dir);
    seconds = 30.0 * (attempt + 1);
    r = kill_while_writing(dir, name, seconds);
  }
  ASSERT_TRUE(r.caught_writing) << "every run finished its write before it could be killed";
  EXPECT_EQ(r.signal, SIGKILL);
  EXPECT_GT(r.temporary_size, 0u);
  // The earlier file, unchanged.
  EXPECT_EQ(slurp(dir / name), kEarlier);
  // Nothing else appeared under the final name; what is left is the killed run's temporary.
  int left = 0;
  for (const auto& e : entries(dir)) {
    EXPECT_TRUE(e == name || is_temporary(e)) << e;
    left += is_temporary(e);
  }
  EXPECT_EQ(left, 1);
  // A run that is not killed replaces the file with a complete log, at least as large as
  // the killed run's temporary (that one was cut off midway, or before its rename), and
  // removes the temporary the killed run left.
  std::string cmd;
  for (const auto& a : long_sim(dir / name, seconds)) cmd += "'" + a + "' ";
  ASSERT_EQ(std::system((cmd + ">/dev/null 2>&1").c_str()), 0);
  const std::string complete = slurp(dir / name);
  EXPECT_EQ(complete.rfind("t,x,y,z,", 0), 0u);
  EXPECT_EQ(complete.back(), '\n');
  EXPECT_GE(complete.size(), r.temporary_size);
  std::printf("[ measured ] killed after %ju of %zu bytes\n", r.temporary_size, complete.size());
  EXPECT_EQ(entries(dir), std::vector<std::string>{name});
  fs::remove_all(dir);
}

TEST(NothingLost, SigkillWithoutAnEarlierFileLeavesNoFile) {
  const fs::path dir = fresh_dir("kill_fresh");
  const std::string name = "fresh.csv";
  KillResult r;
  for (int attempt = 0; attempt < 5 && !r.caught_writing; ++attempt) {
    fs::remove(dir / name);
    remove_temporaries(dir);
    r = kill_while_writing(dir, name, 30.0 * (attempt + 1));
  }
  ASSERT_TRUE(r.caught_writing);
  EXPECT_FALSE(fs::exists(dir / name));
  for (const auto& e : entries(dir)) EXPECT_TRUE(is_temporary(e)) << e;
  fs::remove_all(dir);
}

TEST(NothingLost, SigkillWhileComputingKeepsTheEarlierFile) {
  const fs::path dir = fresh_dir("kill_computing");
  const std::string name = "log.csv";
  io::write_file_atomically(dir / name, kEarlier);
  const pid_t pid = testing::spawn_quietly(
      long_sim(dir / name, 2000.0, 10.0));  // minutes of work: killed long before
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);
  EXPECT_EQ(slurp(dir / name), kEarlier);
  EXPECT_EQ(entries(dir), std::vector<std::string>{name});
  fs::remove_all(dir);
}

// A failed write (the folder does not exist) throws and creates nothing.
TEST(NothingLost, FailedWriteLeavesNothing) {
  const fs::path dir = fresh_dir("failed_write");
  EXPECT_THROW(io::write_file_atomically(dir / "missing" / "x.csv", "data"), std::runtime_error);
  EXPECT_TRUE(entries(dir).empty());
  fs::remove_all(dir);
}

}  // namespace
}  // namespace flatflight::hardening
