// Temporary-file-and-rename writes, folder creation and whole-file reads.
#include "core/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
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

std::string_view read_file_into(const std::string& path, std::vector<char>& buffer) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) {
        const int err = errno;
        if (err == ENOENT) throw Error(path, "no such file");
        throw Error(path, std::string("cannot read: ") + std::strerror(err));
    }
    struct Closer {
        int fd;
        ~Closer() { ::close(fd); }
    } closer{fd};
    struct stat st {};
    if (::fstat(fd, &st) != 0) throw Error(path, std::string("cannot read: ") + std::strerror(errno));
    if (S_ISDIR(st.st_mode)) throw Error(path, "is a folder, not a file");
    // The size is a hint: read to the end, growing the buffer, so a file that changes size
    // (or reports none, as pipes do) is still read whole.
    size_t size = 0;
    if (buffer.size() < size_t(st.st_size) + 1) buffer.resize(size_t(st.st_size) + 1);
    while (true) {
        if (size == buffer.size()) buffer.resize(buffer.size() * 2 + 4096);
        const ssize_t got = ::read(fd, buffer.data() + size, buffer.size() - size);
        if (got < 0) {
            if (errno == EINTR) continue;
            throw Error(path, std::string("cannot read: ") + std::strerror(errno));
        }
        if (got == 0) break;
        size += size_t(got);
    }
    return std::string_view(buffer.data(), size);
}

}  // namespace mstamp::core
