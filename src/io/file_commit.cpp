#include "file_commit.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "flatflight/error.hpp"

namespace flatflight::io::detail {
namespace {

namespace fs = std::filesystem;

std::uint64_t fnv1a(std::string_view s) {
  std::uint64_t h = 14695981039346656037ull;
  for (const char c : s) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ull;
  }
  return h;
}

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

std::string hex(std::uint64_t v, int digits) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return std::string(buf + 16 - digits, static_cast<std::size_t>(digits));
}

// The entries of an open folder (its own descriptor is left open).
std::vector<std::string> entries_of(int folder_fd) {
  std::vector<std::string> names;
  const int dup = ::openat(folder_fd, ".", O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dup < 0) return names;
  DIR* d = ::fdopendir(dup);
  if (!d) {
    ::close(dup);
    return names;
  }
  while (const dirent* e = ::readdir(d)) {
    const std::string_view n = e->d_name;
    if (n != "." && n != "..") names.emplace_back(n);
  }
  ::closedir(d);
  return names;
}

std::atomic<CommitHook> g_hook{nullptr};
std::atomic<bool> g_no_exchange{false};

}  // namespace

void set_commit_hook(CommitHook hook) {
  g_hook.store(hook);
}

void run_commit_hook(CommitStage stage) {
  if (const CommitHook hook = g_hook.load()) hook(stage);
}

void set_exchange_unsupported(bool unsupported) {
  g_no_exchange.store(unsupported);
}

bool exchange_unsupported() {
  return g_no_exchange.load();
}

bool write_all(int fd, std::string_view contents) {
  const char* p = contents.data();
  std::size_t left = contents.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  return true;
}

Fd& Fd::operator=(Fd&& o) noexcept {
  if (this != &o) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = o.release();
  }
  return *this;
}

Fd::~Fd() {
  if (fd_ >= 0) ::close(fd_);
}

void throw_write_error(const fs::path& path, int err) {
  throw std::runtime_error("cannot write " + path.string() + ": " + std::strerror(err));
}

Target resolve_target(const fs::path& path) {
  Target t;
  t.given = path;
  fs::path p = path;
  for (int hops = 0;; ++hops) {
    struct stat st {};
    if (::lstat(p.c_str(), &st) != 0) break;  // not there (yet): it will be created
    if (!S_ISLNK(st.st_mode)) {
      t.exists = true;
      t.st = st;
      break;
    }
    if (hops == 40) throw InputError("file", "too many levels of symbolic links", path.string());
    std::error_code ec;
    const fs::path link = fs::read_symlink(p, ec);
    if (ec) throw_write_error(path, ec.value());
    p = link.is_absolute() ? link : p.parent_path() / link;
  }
  const fs::path name = p.filename();
  if (name.empty() || name == "." || name == "..") {
    throw InputError("file", "does not name a file", path.string());
  }
  t.folder = p.has_parent_path() ? p.parent_path() : fs::path(".");
  t.name = name.string();
  return t;
}

std::string temporary_prefix(std::string_view name) {
  return ".ff-" + hex(fnv1a(name), 12) + "-";
}

std::string temporary_name(std::string_view name, std::string_view suffix) {
  static std::atomic<std::uint64_t> counter{0};
  const auto now =
      static_cast<std::uint64_t>(std::chrono::steady_clock::now().time_since_epoch().count());
  const std::uint64_t r = splitmix64(now ^ (static_cast<std::uint64_t>(::getpid()) << 32) ^
                                     splitmix64(counter.fetch_add(1)));
  return temporary_prefix(name) + hex(r, 8) + std::string(suffix);
}

Fd open_folder(const fs::path& folder, const fs::path& for_message) {
  Fd fd(::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC));
  if (!fd.valid()) throw_write_error(for_message, errno);
  return fd;
}

FolderLock::FolderLock(int folder_fd) : fd_(folder_fd) {
  while (::flock(fd_, LOCK_EX) != 0 && errno == EINTR) {
  }
}

FolderLock::~FolderLock() {
  ::flock(fd_, LOCK_UN);
}

bool lock_if_abandoned(int folder_fd, const std::string& entry, Fd& held) {
  Fd fd(::openat(folder_fd, entry.c_str(), O_RDONLY | O_NOFOLLOW | O_CLOEXEC | O_NONBLOCK));
  if (!fd.valid()) return false;
  if (::flock(fd.get(), LOCK_EX | LOCK_NB) != 0) return false;  // its writer is alive
  held = std::move(fd);
  return true;
}

void remove_abandoned_files(int folder_fd, std::string_view name) {
  const std::string prefix = temporary_prefix(name);
  for (const std::string& e : entries_of(folder_fd)) {
    if (e.rfind(prefix, 0) != 0 || e.size() < 5 || e.compare(e.size() - 5, 5, ".part") != 0) {
      continue;
    }
    Fd held;
    if (lock_if_abandoned(folder_fd, e, held)) ::unlinkat(folder_fd, e.c_str(), 0);
  }
}

std::vector<std::string> folder_entries(int folder_fd) {
  return entries_of(folder_fd);
}

}  // namespace flatflight::io::detail
