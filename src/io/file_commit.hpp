#pragma once
// Filesystem plumbing shared by write_file_atomically and OutputSet: where a target really
// is (links followed), short temporary names, a lock on the folder while leftovers are
// cleaned and a temporary is created, and the cleaning itself. Internal to src/io.
#include <sys/stat.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace flatflight::io::detail {

// A file descriptor closed on scope exit.
class Fd {
 public:
  Fd() = default;
  explicit Fd(int fd) : fd_(fd) {}
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  Fd(Fd&& o) noexcept : fd_(o.release()) {}
  Fd& operator=(Fd&& o) noexcept;
  ~Fd();
  int get() const { return fd_; }
  bool valid() const { return fd_ >= 0; }
  int release() {
    const int fd = fd_;
    fd_ = -1;
    return fd;
  }

 private:
  int fd_ = -1;
};

[[noreturn]] void throw_write_error(const std::filesystem::path& path, int err);

// write(2) until done; false with errno set on failure.
bool write_all(int fd, std::string_view contents);

// Points where a commit can be interrupted, for the tests that SIGKILL a writer at each one
// (tests/hardening/test_output_set_kill.cpp). The hook runs after the named step.
enum class CommitStage {
  kFileTemporaryCreated,  // write_file_atomically: the locked temporary exists, empty
  kFileTemporaryWritten,  // ... written and fsync'ed, not renamed yet
  kFileRenamed,           // ... renamed over the target
  kStagingCreated,        // OutputSet: the staging folder exists
  kFileAdded,             // ... after each add()
  kManifestWritten,       // ... commit: the manifest is in the staging folder, fsync'ed
  kMarkedComplete,        // ... the staging folder renamed to ".new"
  kOldMovedAside,         // ... fallback only: the target renamed to ".old"
  kSwapped,               // ... the new set is the target
  kOldRenamed,            // ... exchange only: the old set renamed to ".old"
  kOldPartlyRemoved,      // ... one file of the old set removed
  kDone,
};
using CommitHook = void (*)(CommitStage);
// Process-wide; nullptr (the default) for none.
void set_commit_hook(CommitHook hook);
void run_commit_hook(CommitStage stage);
// Makes OutputSet take the fallback path, as on a filesystem without RENAME_EXCHANGE.
void set_exchange_unsupported(bool unsupported);
bool exchange_unsupported();

// The path an output really goes to: symbolic links followed (up to 40), split into the
// folder that holds it and its name there.
struct Target {
  std::filesystem::path given;   // as the caller wrote it, for messages
  std::filesystem::path folder;  // "." when the path has no folder part
  std::string name;
  bool exists = false;
  struct stat st {};  // when exists
};
// InputError("file", ...) for a path without a file name ("dir/", "..").
Target resolve_target(const std::filesystem::path& path);

// ".ff-<12 hex of a hash of name>-": every temporary for that name starts so.
std::string temporary_prefix(std::string_view name);
// temporary_prefix(name) + 8 random hex digits + suffix.
std::string temporary_name(std::string_view name, std::string_view suffix);

// The folder, open for locking, fsync and *at() calls. Throws via throw_write_error.
Fd open_folder(const std::filesystem::path& folder, const std::filesystem::path& for_message);

// flock(LOCK_EX) for the scope: cleaning leftovers and creating a (locked) temporary happen
// under it, so no writer's fresh temporary is taken for a dead one's.
class FolderLock {
 public:
  explicit FolderLock(int folder_fd);
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;
  ~FolderLock();

 private:
  int fd_;
};

// The names in an open folder, "." and ".." left out.
std::vector<std::string> folder_entries(int folder_fd);

// True when nobody holds a lock on the entry (its writer is gone): it takes the lock.
bool lock_if_abandoned(int folder_fd, const std::string& entry, Fd& held);

// Removes the abandoned temporary files of `name` (suffix ".part"). Call under FolderLock.
void remove_abandoned_files(int folder_fd, std::string_view name);

}  // namespace flatflight::io::detail
