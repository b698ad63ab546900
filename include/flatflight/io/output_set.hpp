#pragma once
// A folder of outputs committed as one set (docs/errors.md, "Outputs"), so a run that fails or
// is killed never leaves a mix of two runs (a new trajectory.json beside an old summary.json).
//
//   io::OutputSet out("runs/a", {"trajectory.json", "log.csv", "summary.json"},
//                     {.inputs = {waypoint_file}});   // refusals happen here, before any work
//   out.add("trajectory.json", text);  ...            // staged, fsync'ed
//   out.commit();                                      // one atomic step; without it, nothing
//
// How: the files are written into a staging folder beside the target (".ff-<hash>-<rand>.tmp",
// 29 bytes whatever the target's name), with a manifest (.flatflight-set.json, listing them);
// commit fsyncs it, renames it to ".new" (complete), swaps it with the target in one
// renameat2(RENAME_EXCHANGE) (a plain rename when there is no target yet), renames the old set
// to ".old" and removes it. A kill at any point leaves the target holding the old set whole or
// the new set whole; the next OutputSet for the same target removes the leftovers (each
// staging folder is locked by its live writer, so only a dead run's are taken).
//
// Fallback: on a filesystem without RENAME_EXCHANGE (EINVAL), the target is renamed to
// ".old" and the new set renamed in: a kill between those two renames leaves no target but
// both sets whole beside it, and the next OutputSet for the target renames the complete new set
// in. ext4, xfs, btrfs and tmpfs have RENAME_EXCHANGE.
//
// The target is replaced as a whole, so it is refused (InputError(field, ...)) when it holds
// anything but a previous output set: files its manifest lists, or files this set declares
// (an output folder written before manifests existed). A link
// to a folder is followed (the folder it points to is replaced; the link stays); the replaced
// folder's permission bits are kept. Missing parent folders are created, and removed again when the
// set is not committed.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "flatflight/error.hpp"

namespace flatflight::io {

inline constexpr const char* kOutputSetManifest = ".flatflight-set.json";

struct OutputSetOptions {
  // Files the run reads: refused when one of them is inside the target folder (or is it),
  // since committing replaces the folder whole.
  std::vector<std::filesystem::path> inputs;
  std::string field = "out";  // named in the refusals (the option that gave the folder)
};

class OutputSet {
 public:
  // `files`: the plain file names the set may hold (no '/', not the manifest, each once):
  // those it adds, and those it may add in another run (a report.html, left out when the
  // report bundle is not built), which a later set for the folder may then replace. A file
  // derived from the outputs (the run report) is built from staged_folder() and added
  // before the commit, so that it is committed with them.
  // Throws InputError(field, ...) for a target that is a file or holds other files, and for
  // an input inside it; std::runtime_error when the staging folder cannot be created.
  OutputSet(std::filesystem::path folder, std::vector<std::string> files,
            const OutputSetOptions& options = {});
  OutputSet(const OutputSet&) = delete;
  OutputSet& operator=(const OutputSet&) = delete;
  // Moving hands over the staging folder and its lock; the moved-from set is inert.
  OutputSet(OutputSet&& other) noexcept;
  OutputSet& operator=(OutputSet&&) = delete;
  // Not committed: the staging folder (and any parent folder this set created) is removed;
  // the target is untouched.
  ~OutputSet();

  // Writes one of the declared files into the staging folder and fsyncs it.
  void add(std::string_view name, std::string_view contents);
  // add(name, make()), where an InputError from make() that names no file (a formatter's
  // refusal of a non-finite number, say) is given this file's path.
  template <class Make>
  void add_formatted(std::string_view name, Make&& make) {
    std::string contents;
    try {
      contents = make();
    } catch (const InputError& e) {
      if (!e.file().empty()) throw;
      throw InputError(e.field(), e.message(), path(name).string(), e.line());
    }
    add(name, contents);
  }
  // Swaps the staged set in: the files added, listed in the manifest. Throws InputError
  // when the target changed meanwhile so that it would now be refused, std::runtime_error
  // when the system fails; the target then still holds its previous set.
  void commit();

  // Where a file is once committed (the target folder as given / name).
  std::filesystem::path path(std::string_view name) const;
  // The staging folder holding the files added so far, for a file derived from them that
  // belongs to the same set (the run report, read from the staged outputs).
  std::filesystem::path staged_folder() const;
  const std::filesystem::path& folder() const { return given_; }
  bool committed() const { return committed_; }

 private:
  void check_target() const;
  void remove_staging() noexcept;

  std::filesystem::path given_;   // as the caller wrote it
  std::filesystem::path parent_;  // the folder holding the real target
  std::string name_;              // the real target's name in parent_
  std::vector<std::string> files_;
  std::vector<bool> added_;
  OutputSetOptions options_;
  std::vector<std::filesystem::path> created_parents_;  // deepest last
  int parent_fd_ = -1;
  int staging_fd_ = -1;  // locked (flock) while this set lives
  std::string staging_;  // name of the staging folder in parent_
  bool committed_ = false;
};

}  // namespace flatflight::io
