// Writing files so that an interrupted run never leaves a truncated file under the final name.
#pragma once

#include <functional>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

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

/// The whole content of a file read into `buffer` (grown as needed, reused between calls so a
/// sequence of frames costs no allocation); the view is valid until `buffer` changes. Throws
/// mstamp::Error naming the file when it cannot be read.
std::string_view read_file_into(const std::string& path, std::vector<char>& buffer);

}  // namespace mstamp::core
