#include "flatflight/io/output_set.hpp"

#include <fcntl.h>
#include <stdio.h>  // renameat2, RENAME_EXCHANGE, RENAME_NOREPLACE (glibc, _GNU_SOURCE)
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>
#include <system_error>
#include <utility>

#include "file_commit.hpp"
#include "flatflight/error.hpp"
#include "flatflight/io/atomic_file.hpp"

namespace flatflight::io {
namespace {

namespace fs = std::filesystem;
using detail::CommitStage;
using detail::run_commit_hook;

constexpr const char* kManifestFormat = "flatflight-output-set";

bool ends_with(const std::string& s, std::string_view suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string with_suffix(const std::string& staging, std::string_view suffix) {
  return staging.substr(0, staging.size() - 4) + std::string(suffix);
}

bool exists_at(int folder_fd, const std::string& name, struct stat* st = nullptr) {
  struct stat local {};
  return ::fstatat(folder_fd, name.c_str(), st ? st : &local, AT_SYMLINK_NOFOLLOW) == 0;
}

void remove_tree(const fs::path& folder, const std::string& name) noexcept {
  std::error_code ec;
  fs::remove_all(folder / name, ec);
}

// The files a manifest lists; empty when there is none or it does not parse.
std::set<std::string> manifest_files(int folder_fd) {
  std::set<std::string> out;
  const detail::Fd fd(::openat(folder_fd, kOutputSetManifest, O_RDONLY | O_CLOEXEC | O_NOFOLLOW));
  if (!fd.valid()) return out;
  std::string text;
  char buf[4096];
  for (ssize_t n; (n = ::read(fd.get(), buf, sizeof buf)) > 0 && text.size() < (1u << 20);) {
    text.append(buf, static_cast<std::size_t>(n));
  }
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (!j.is_object() || j.value("format", "") != kManifestFormat) return out;
  const auto files = j.find("files");
  if (files == j.end() || !files->is_array()) return out;
  for (const auto& f : *files) {
    if (f.is_string()) out.insert(f.get<std::string>());
  }
  return out;
}

// Read-only to us: no write permission for the effective user, or (for root, who may write
// anything) no write bit at all; the policy of write_file_atomically.
bool read_only(int folder_fd, const std::string& name, const struct stat& st) {
  if ((st.st_mode & 0222) == 0) return true;
  return ::faccessat(folder_fd, name.c_str(), W_OK, AT_EACCESS) != 0 && errno == EACCES;
}

void validate_names(const std::vector<std::string>& files) {
  std::set<std::string> seen;
  for (const std::string& f : files) {
    if (f.empty() || f == "." || f == ".." || f.find('/') != std::string::npos ||
        f == kOutputSetManifest || f.rfind(".ff-", 0) == 0) {
      throw std::invalid_argument("OutputSet: '" + f + "' is not a plain file name it may hold");
    }
    if (!seen.insert(f).second) {
      throw std::invalid_argument("OutputSet: '" + f + "' is declared twice");
    }
  }
}

}  // namespace

OutputSet::OutputSet(fs::path folder, std::vector<std::string> files,
                     const OutputSetOptions& options)
    : given_(std::move(folder)), files_(std::move(files)), options_(options) {
  validate_names(files_);
  added_.assign(files_.size(), false);
  const std::string& field = options_.field;
  const std::string shown = "'" + given_.string() + "'";

  // The real target: absolute (so "." and "runs/a/" have a name), links followed.
  std::error_code ec;
  fs::path absolute = fs::absolute(given_, ec).lexically_normal();
  if (!absolute.has_filename() && absolute.has_parent_path() && absolute != absolute.root_path()) {
    absolute = absolute.parent_path();  // "runs/a/" -> "runs/a"
  }
  if (absolute == absolute.root_path() || absolute.filename() == "..") {
    throw InputError(field, shown + " cannot be replaced as an output folder");
  }
  const detail::Target t = detail::resolve_target(absolute);
  if (t.exists && !S_ISDIR(t.st.st_mode)) {
    throw InputError(field, shown + " is a file, not a folder");
  }
  parent_ = t.folder;
  name_ = t.name;

  // Inputs inside the folder would be lost with the old set.
  if (t.exists) {
    for (const fs::path& input : options_.inputs) {
      fs::path p = fs::weakly_canonical(fs::absolute(input, ec), ec);
      if (ec || !fs::exists(p, ec)) continue;
      for (; !p.empty(); p = p.parent_path()) {
        struct stat st {};
        if (::stat(p.c_str(), &st) == 0 && st.st_dev == t.st.st_dev && st.st_ino == t.st.st_ino) {
          throw InputError(field, shown + " holds the input '" + input.string() +
                                      "': the folder is replaced as a whole, so the input "
                                      "would be lost (choose another folder)");
        }
        if (p == p.root_path()) break;
      }
    }
  }

  // Missing parents are created now (so a folder we cannot create fails before any work)
  // and removed again if the set is never committed.
  std::vector<fs::path> missing;
  for (fs::path p = parent_; !p.empty() && !fs::exists(p, ec); p = p.parent_path()) {
    missing.push_back(p);
    if (p == p.root_path()) break;
  }
  for (auto it = missing.rbegin(); it != missing.rend(); ++it) {
    if (::mkdir(it->c_str(), 0777) != 0 && errno != EEXIST) {
      const int err = errno;
      for (auto made = created_parents_.rbegin(); made != created_parents_.rend(); ++made) {
        ::rmdir(made->c_str());
      }
      detail::throw_write_error(given_, err);
    }
    created_parents_.push_back(*it);
  }
  try {
    detail::Fd parent = detail::open_folder(parent_, given_);
    {
      const detail::FolderLock lock(parent.get());
      // Leftovers of dead runs: a complete ".new" with no target is rolled forward (the
      // fallback's window), everything else is removed.
      const std::string prefix = detail::temporary_prefix(name_);
      std::vector<std::string> leftovers;
      for (const std::string& e : detail::folder_entries(parent.get())) {
        if (e.rfind(prefix, 0) == 0 &&
            (ends_with(e, ".new") || ends_with(e, ".tmp") || ends_with(e, ".old"))) {
          leftovers.push_back(e);
        }
      }
      std::stable_partition(leftovers.begin(), leftovers.end(),
                            [](const std::string& e) { return ends_with(e, ".new"); });
      for (const std::string& e : leftovers) {
        detail::Fd held;
        if (!detail::lock_if_abandoned(parent.get(), e, held)) continue;
        if (ends_with(e, ".new") && !exists_at(parent.get(), name_) &&
            ::renameat(parent.get(), e.c_str(), parent.get(), name_.c_str()) == 0) {
          ::fsync(parent.get());
          continue;
        }
        remove_tree(parent_, e);
      }
      parent_fd_ = parent.release();
      check_target();
      staging_ = detail::temporary_name(name_, ".tmp");
      if (::mkdirat(parent_fd_, staging_.c_str(), 0777) != 0) {
        detail::throw_write_error(given_, errno);
      }
      staging_fd_ = ::openat(parent_fd_, staging_.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
      if (staging_fd_ < 0) detail::throw_write_error(given_, errno);
      ::flock(staging_fd_, LOCK_EX);  // before the folder lock goes: never taken for dead
    }
  } catch (...) {
    remove_staging();
    if (staging_fd_ >= 0) ::close(staging_fd_);
    if (parent_fd_ >= 0) ::close(parent_fd_);
    throw;
  }
  run_commit_hook(CommitStage::kStagingCreated);
}

OutputSet::OutputSet(OutputSet&& o) noexcept
    : given_(std::move(o.given_)),
      parent_(std::move(o.parent_)),
      name_(std::move(o.name_)),
      files_(std::move(o.files_)),
      added_(std::move(o.added_)),
      options_(std::move(o.options_)),
      created_parents_(std::move(o.created_parents_)),
      parent_fd_(std::exchange(o.parent_fd_, -1)),
      staging_fd_(std::exchange(o.staging_fd_, -1)),
      staging_(std::move(o.staging_)),
      committed_(o.committed_) {
  o.staging_.clear();
  o.created_parents_.clear();
}

OutputSet::~OutputSet() {
  if (!committed_) remove_staging();
  if (staging_fd_ >= 0) ::close(staging_fd_);
  if (parent_fd_ >= 0) ::close(parent_fd_);
}

void OutputSet::remove_staging() noexcept {
  if (!staging_.empty()) remove_tree(parent_, staging_);
  staging_.clear();
  for (auto it = created_parents_.rbegin(); it != created_parents_.rend(); ++it) {
    ::rmdir(it->c_str());  // only if empty: anything else put there stays
  }
  created_parents_.clear();
}

void OutputSet::check_target() const {
  const std::string& field = options_.field;
  const std::string shown = "'" + given_.string() + "'";
  struct stat st {};
  if (!exists_at(parent_fd_, name_, &st)) return;
  if (!S_ISDIR(st.st_mode)) throw InputError(field, shown + " is not a folder");
  if (read_only(parent_fd_, name_, st)) {
    throw InputError(field, shown + " is read-only: refusing to replace it");
  }
  const detail::Fd target(
      ::openat(parent_fd_, name_.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC | O_NOFOLLOW));
  if (!target.valid()) detail::throw_write_error(given_, errno);
  std::set<std::string> allowed = manifest_files(target.get());
  allowed.insert(files_.begin(), files_.end());
  allowed.insert(kOutputSetManifest);
  std::vector<std::string> foreign;
  for (const std::string& e : detail::folder_entries(target.get())) {
    struct stat est {};
    if (!allowed.count(e) || (::fstatat(target.get(), e.c_str(), &est, AT_SYMLINK_NOFOLLOW) == 0 &&
                              S_ISDIR(est.st_mode))) {
      foreign.push_back(e);
    }
  }
  if (!foreign.empty()) {
    std::sort(foreign.begin(), foreign.end());
    const std::string more =
        foreign.size() > 1 ? " and " + std::to_string(foreign.size() - 1) + " more" : "";
    throw InputError(field, shown + " holds " + quote_token(foreign.front()) + more +
                                ", which is not part of a flatflight output set: the folder is "
                                "replaced as a whole (choose a new or empty folder)");
  }
}

std::filesystem::path OutputSet::path(std::string_view name) const {
  return given_ / std::string(name);
}

std::filesystem::path OutputSet::staged_folder() const { return parent_ / staging_; }

void OutputSet::add(std::string_view name, std::string_view contents) {
  const auto it = std::find(files_.begin(), files_.end(), name);
  if (it == files_.end()) {
    throw std::invalid_argument("OutputSet: '" + std::string(name) + "' was not declared");
  }
  const auto k = static_cast<std::size_t>(it - files_.begin());
  if (added_[k]) throw std::invalid_argument("OutputSet: '" + *it + "' added twice");
  if (committed_) throw std::logic_error("OutputSet: add after commit");
  const detail::Fd fd(::openat(staging_fd_, it->c_str(),
                               O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC | O_NOFOLLOW, 0666));
  if (!fd.valid()) detail::throw_write_error(path(name), errno);
  if (!detail::write_all(fd.get(), contents) || ::fsync(fd.get()) != 0) {
    detail::throw_write_error(path(name), errno);
  }
  added_[k] = true;
  run_commit_hook(CommitStage::kFileAdded);
}

void OutputSet::commit() {
  if (committed_) throw std::logic_error("OutputSet: committed twice");
  std::vector<std::string> added;
  for (std::size_t k = 0; k < files_.size(); ++k) {
    if (added_[k]) added.push_back(files_[k]);
  }
  nlohmann::json manifest = {{"format", kManifestFormat}, {"version", 1}, {"files", added}};
  const std::string text =
      manifest.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
  {
    const detail::Fd fd(::openat(staging_fd_, kOutputSetManifest,
                                 O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC | O_NOFOLLOW, 0666));
    if (!fd.valid() || !detail::write_all(fd.get(), text) || ::fsync(fd.get()) != 0) {
      detail::throw_write_error(path(kOutputSetManifest), errno);
    }
  }
  run_commit_hook(CommitStage::kManifestWritten);
  if (::fsync(staging_fd_) != 0) detail::throw_write_error(given_, errno);

  check_target();  // it may have changed while the run worked
  struct stat target {};
  const bool target_exists = exists_at(parent_fd_, name_, &target);
  if (target_exists && ::fchmod(staging_fd_, target.st_mode & 07777) != 0) {
    detail::throw_write_error(given_, errno);
  }
  const std::string complete = with_suffix(staging_, ".new");
  const std::string old = with_suffix(staging_, ".old");
  if (::renameat(parent_fd_, staging_.c_str(), parent_fd_, complete.c_str()) != 0) {
    detail::throw_write_error(given_, errno);
  }
  staging_ = complete;
  ::fsync(parent_fd_);
  run_commit_hook(CommitStage::kMarkedComplete);

  const char* from = complete.c_str();
  const char* to = name_.c_str();
  bool old_aside = false;  // the old set is at `old`
  if (!target_exists) {
    if (::renameat2(parent_fd_, from, parent_fd_, to, RENAME_NOREPLACE) != 0) {
      if (errno != EINVAL && errno != ENOSYS) detail::throw_write_error(given_, errno);
      if (::renameat(parent_fd_, from, parent_fd_, to) != 0) {
        detail::throw_write_error(given_, errno);
      }
    }
    run_commit_hook(CommitStage::kSwapped);
  } else if (!detail::exchange_unsupported() &&
             ::renameat2(parent_fd_, from, parent_fd_, to, RENAME_EXCHANGE) == 0) {
    run_commit_hook(CommitStage::kSwapped);
    // The old set now carries the ".new" name; a ".new" must always be a complete new set.
    old_aside = ::renameat(parent_fd_, from, parent_fd_, old.c_str()) == 0;
    run_commit_hook(CommitStage::kOldRenamed);
  } else {
    if (!detail::exchange_unsupported() && errno != EINVAL && errno != ENOSYS) {
      detail::throw_write_error(given_, errno);
    }
    // Two renames; between them there is no target (the next OutputSet rolls forward).
    if (::renameat(parent_fd_, to, parent_fd_, old.c_str()) != 0) {
      detail::throw_write_error(given_, errno);
    }
    run_commit_hook(CommitStage::kOldMovedAside);
    if (::renameat(parent_fd_, from, parent_fd_, to) != 0) {
      const int err = errno;
      ::renameat(parent_fd_, old.c_str(), parent_fd_, to);  // put the old set back
      detail::throw_write_error(given_, err);
    }
    old_aside = true;
    run_commit_hook(CommitStage::kSwapped);
  }
  committed_ = true;
  staging_.clear();
  ::fsync(parent_fd_);

  if (old_aside) {
    const detail::Fd old_fd(
        ::openat(parent_fd_, old.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC | O_NOFOLLOW));
    if (old_fd.valid()) {
      for (const std::string& e : detail::folder_entries(old_fd.get())) {
        if (::unlinkat(old_fd.get(), e.c_str(), 0) != 0) remove_tree(parent_ / old, e);
        run_commit_hook(CommitStage::kOldPartlyRemoved);
      }
    }
    ::unlinkat(parent_fd_, old.c_str(), AT_REMOVEDIR);
  } else if (target_exists) {
    remove_tree(parent_, complete);  // exchanged but not renamed: the old set, still
  }
  created_parents_.clear();
  if (staging_fd_ >= 0) ::close(staging_fd_);  // releases the lock on what is now the target
  staging_fd_ = -1;
  run_commit_hook(CommitStage::kDone);
}

}  // namespace flatflight::io
