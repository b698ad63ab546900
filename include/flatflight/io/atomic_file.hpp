#pragma once
// Outputs are written atomically: to a temporary file beside the target, flushed and
// fsync'ed, then renamed over it. A run killed midway leaves the earlier file untouched and
// no partial file under the final name.
#include <filesystem>
#include <string>
#include <string_view>

namespace flatflight::io {

// Throws std::runtime_error naming the path on any failure (the temporary is removed).
void write_file_atomically(const std::filesystem::path& path, std::string_view contents);

// Reads a whole file; throws InputError("file", ...) naming the path when it cannot.
std::string read_file(const std::filesystem::path& path);

// Shortest decimal text that reads back as exactly the same double ("%.17g" trimmed).
std::string format_double(double value);

}  // namespace flatflight::io
