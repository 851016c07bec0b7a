#include <sinew/common/atomic_file.hpp>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <sinew/common/error.hpp>

namespace sinew {

void write_file_atomically(const std::filesystem::path& path, std::string_view contents)
{
    namespace fs = std::filesystem;
    std::error_code ec;
    const fs::path folder = path.has_parent_path() ? path.parent_path() : fs::path(".");
    fs::create_directories(folder, ec);
    if (ec) fail("{}: cannot create folder: {}", folder.string(), ec.message());

    // mkstemp gives a unique name in the same folder, so the final rename stays on one file
    // system and is atomic.
    std::string temp_leaf = ".";
    temp_leaf += path.filename().string();
    temp_leaf += ".XXXXXX";
    std::string temp_name = (folder / temp_leaf).string();
    const int fd = ::mkstemp(temp_name.data());
    if (fd < 0) fail("{}: cannot write: {}", path.string(), std::strerror(errno));

    auto fail_and_remove = [&](const char* what) {
        const int saved = errno;
        ::close(fd);
        ::unlink(temp_name.c_str());
        fail("{}: {}: {}", path.string(), what, std::strerror(saved));
    };
    const char* data = contents.data();
    std::size_t left = contents.size();
    while (left > 0) {
        const ssize_t written = ::write(fd, data, left);
        if (written < 0) {
            if (errno == EINTR) continue;
            fail_and_remove("write failed");
        }
        data += written;
        left -= static_cast<std::size_t>(written);
    }
    if (::fchmod(fd, 0644) != 0) fail_and_remove("cannot set permissions");
    if (::fsync(fd) != 0) fail_and_remove("cannot flush to disk");
    if (::close(fd) != 0) {
        ::unlink(temp_name.c_str());
        fail("{}: close failed: {}", path.string(), std::strerror(errno));
    }
    if (::rename(temp_name.c_str(), path.c_str()) != 0) {
        const int saved = errno;
        ::unlink(temp_name.c_str());
        fail("{}: cannot replace file: {}", path.string(), std::strerror(saved));
    }
}

}  // namespace sinew
