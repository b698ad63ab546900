#include "flatflight/io/atomic_file.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <system_error>

#include "file_commit.hpp"
#include "flatflight/error.hpp"

namespace flatflight::io {
namespace {

namespace fs = std::filesystem;

// Refusals of the policy in atomic_file.hpp for an existing target.
void check_replaceable(const detail::Target& t) {
  if (!t.exists) return;
  if (S_ISDIR(t.st.st_mode)) throw InputError("file", "is a directory, not a file", t.given);
  if (!S_ISREG(t.st.st_mode)) {
    throw InputError("file", "is not a regular file: refusing to replace it", t.given);
  }
  const fs::path real = t.folder / t.name;
  // Root may write anything; a file with no write bit at all is still read-only to us.
  const bool no_write_bit = (t.st.st_mode & 0222) == 0;
  if (no_write_bit ||
      (::faccessat(AT_FDCWD, real.c_str(), W_OK, AT_EACCESS) != 0 && errno == EACCES)) {
    throw InputError("file", "is read-only: refusing to replace it", t.given);
  }
}

}  // namespace

void write_file_atomically(const fs::path& path, std::string_view contents) {
  const detail::Target t = detail::resolve_target(path);
  check_replaceable(t);
  const detail::Fd folder = detail::open_folder(t.folder, path);
  std::string tmp;
  detail::Fd fd;
  {
    const detail::FolderLock lock(folder.get());
    detail::remove_abandoned_files(folder.get(), t.name);
    for (int attempt = 0; attempt < 8 && !fd.valid(); ++attempt) {
      tmp = detail::temporary_name(t.name, ".part");
      fd = detail::Fd(::openat(folder.get(), tmp.c_str(),
                               O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC | O_NOFOLLOW, 0666));
      if (!fd.valid() && errno != EEXIST) break;
    }
    if (!fd.valid()) detail::throw_write_error(path, errno);
    // Locked before the folder lock is released: a cleaner never takes a live temporary.
    ::flock(fd.get(), LOCK_EX);
  }
  detail::run_commit_hook(detail::CommitStage::kFileTemporaryCreated);
  int err = 0;
  if (!detail::write_all(fd.get(), contents)) err = errno;
  if (!err && t.exists) {
    // Keep the replaced file's permissions; owner and group only where we may.
    if (::fchmod(fd.get(), t.st.st_mode & 07777) != 0) err = errno;
    if (!err && (t.st.st_uid != ::geteuid() || t.st.st_gid != ::getegid())) {
      [[maybe_unused]] const int ignored = ::fchown(fd.get(), t.st.st_uid, t.st.st_gid);
    }
  }
  if (!err && ::fsync(fd.get()) != 0) err = errno;
  if (!err) detail::run_commit_hook(detail::CommitStage::kFileTemporaryWritten);
  if (!err && ::renameat(folder.get(), tmp.c_str(), folder.get(), t.name.c_str()) != 0) {
    err = errno;
  }
  if (err) {
    ::unlinkat(folder.get(), tmp.c_str(), 0);
    detail::throw_write_error(path, err);
  }
  // The rename itself is durable once the folder is.
  ::fsync(folder.get());
  detail::run_commit_hook(detail::CommitStage::kFileRenamed);
}

std::string read_file(const fs::path& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    throw InputError("file", "is a directory, not a file", path.string());
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("file", "cannot open for reading", path.string());
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string format_double(double value) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof(buf), value);
  return std::string(buf, r.ptr);
}

void refuse_output_over_inputs(const fs::path& output, std::span<const fs::path> inputs,
                               const std::string& field) {
  struct stat out {};
  if (::stat(output.c_str(), &out) != 0) return;  // not there yet: it cannot be an input
  for (const fs::path& input : inputs) {
    struct stat in {};
    if (::stat(input.c_str(), &in) != 0) continue;
    if (in.st_dev == out.st_dev && in.st_ino == out.st_ino) {
      throw InputError(field, "'" + output.string() + "' is the input file '" + input.string() +
                                  "': refusing to overwrite an input (choose another output)");
    }
  }
}

}  // namespace flatflight::io
