#pragma once
// Writing one output file so that it means what it says (docs/errors.md, "Outputs").
//
// The file is written to a temporary beside its target, fsync'ed, renamed over the target and
// the folder fsync'ed: a run that fails or is killed at any point leaves the earlier file whole
// and never a partial file under the final name. The temporary's name is short and bounded
// (".ff-<12 hex>-<8 hex>.part", 30 bytes, from a hash of the target's name), so a target name
// of up to 255 bytes can be written; a write removes what killed writes to the same target
// left behind (a temporary is locked while it is written, so a live writer's is never taken).
//
// What is already there follows one policy, that of writing into the existing file:
//  - a symbolic link is followed: the file it points to is replaced and the link stays;
//  - an existing file keeps its permission bits (and its owner and group where allowed) and
//    must be writable: a read-only file is refused, as opening it for writing would be (and
//    a file without any write bit is refused even to root);
//  - a directory or another non-regular file under the name is refused;
//  - a hard-linked file is the exception: the name gets the new file, other names keep the
//    old contents.
// Folders of several files are committed as one set by io::OutputSet (io/output_set.hpp).
#include <filesystem>
#include <span>
#include <string>
#include <string_view>

namespace flatflight::io {

// The policy refusals above throw InputError("file", ..., path); failures of the system (no
// such folder, no space, permissions on the folder) throw std::runtime_error
// "cannot write PATH: REASON". The temporary is removed either way.
void write_file_atomically(const std::filesystem::path& path, std::string_view contents);

// Reads a whole file; throws InputError("file", ...) naming the path when it cannot.
std::string read_file(const std::filesystem::path& path);

// Shortest decimal text that reads back as exactly the same double (std::to_chars); "nan",
// "inf", "-inf" for the values no file may hold: writers refuse those before they get here
// (io::CsvTable, the trajectory and log writers, io::json_text), naming the field.
std::string format_double(double value);

// Refuses an output file that is one of the inputs (`plan w.yaml --out w.yaml`): the same
// file after following links (device and inode), so another spelling of the path or a link
// to the input is caught. InputError(field, ...) names both; inputs that do not exist and an
// output that does not exist yet pass.
void refuse_output_over_inputs(const std::filesystem::path& output,
                               std::span<const std::filesystem::path> inputs,
                               const std::string& field = "out");

}  // namespace flatflight::io
