// Writing files so that an interrupted run never leaves a truncated file under the final name.
#pragma once

#include <functional>
#include <ostream>
#include <string>

namespace mstamp::core {

/// Writes through `write` to a temporary file beside `path` (creating missing parent
/// folders), flushes, then renames it over `path`. On any failure (the writer throws, the disk fills, the folder is not writable) the
/// temporary is removed, `path` is left as it was, and mstamp::Error names `path`.
void write_file_atomically(const std::string& path,
                           const std::function<void(std::ostream&)>& write);

/// Creates a folder and its parents; throws mstamp::Error when it cannot.
void make_directories(const std::string& dir);

/// The whole content of a file; throws mstamp::Error naming the file when it cannot be read.
std::string read_file(const std::string& path);

}  // namespace mstamp::core
