// Temporary-file-and-rename writes, folder creation and whole-file reads.
#include "core/atomic_file.h"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.h"

namespace mstamp::core {

namespace fs = std::filesystem;

void write_file_atomically(const std::string& path,
                           const std::function<void(std::ostream&)>& write) {
    static std::atomic<unsigned> counter{0};
    const fs::path final_path(path);
    const fs::path tmp = final_path.parent_path() /
                         ("." + final_path.filename().string() + ".tmp" +
                          std::to_string(::getpid()) + "_" + std::to_string(counter++));
    if (!final_path.parent_path().empty()) {
        std::error_code ec;
        fs::create_directories(final_path.parent_path(), ec);  // a failure shows at open below
    }
    try {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        if (!out) throw Error(path, std::string("cannot write: ") + std::strerror(errno));
        write(out);
        out.flush();
        if (!out) throw Error(path, "write failed (disk full?)");
        out.close();
        if (out.fail()) throw Error(path, "write failed (disk full?)");
        std::error_code ec;
        fs::rename(tmp, final_path, ec);
        if (ec) throw Error(path, "cannot rename the temporary file: " + ec.message());
    } catch (...) {
        std::error_code ec;
        fs::remove(tmp, ec);
        throw;
    }
}

void make_directories(const std::string& dir) {
    if (dir.empty()) return;
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec || !fs::is_directory(dir)) throw Error(dir, "cannot create folder: " + ec.message());
    if (::access(dir.c_str(), W_OK) != 0) throw Error(dir, "folder is not writable");
}

std::string read_file(const std::string& path) {
    std::error_code dir_ec;
    if (fs::is_directory(path, dir_ec)) throw Error(path, "is a folder, not a file");
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        std::error_code ec;
        if (!fs::exists(path, ec)) throw Error(path, "no such file");
        throw Error(path, std::string("cannot read: ") + std::strerror(errno));
    }
    std::ostringstream ss;
    ss << in.rdbuf();
    return std::move(ss).str();
}

}  // namespace mstamp::core
