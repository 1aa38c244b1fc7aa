#include "core/paths.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "core/error.hpp"

namespace gran {

namespace {

/// Folder part of a path, with its trailing '/' ("" for the current folder).
std::string folder_of_path(const std::string& path)
{
    auto slash = path.rfind('/');
    return slash == std::string::npos ? "" : path.substr(0, slash + 1);
}

} // namespace

void check_writable(const std::string& path)
{
    if (path.empty() || path == "-") return;
    struct stat st;
    if (::stat(path.c_str(), &st) == 0) {
        if (S_ISDIR(st.st_mode)) throw Failure(path + ": cannot create: is a folder");
        if (!S_ISREG(st.st_mode)) {
            if (::access(path.c_str(), W_OK) != 0) throw Failure(path + ": cannot open for writing: " + std::strerror(errno));
            return;
        }
    }
    std::string dir = folder_of_path(path);
    if (dir.empty()) dir.assign(1, '.');
    std::string shown = dir;
    if (shown.size() > 1 && shown.back() == '/') shown.pop_back();
    if (::stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode))
        throw Failure(path + ": cannot create: folder '" + shown + "' does not exist");
    if (::access(dir.c_str(), W_OK | X_OK) != 0)
        throw Failure(path + ": cannot create: folder '" + shown + "' is not writable");
}

void check_folder_creatable(const std::string& dir)
{
    std::string d = dir;
    while (d.size() > 1 && d.back() == '/') d.pop_back();
    for (;;) {
        struct stat st;
        if (::stat(d.c_str(), &st) == 0) {
            if (!S_ISDIR(st.st_mode)) throw Failure(dir + ": cannot create folder: '" + d + "' is not a folder");
            if (::access(d.c_str(), W_OK | X_OK) != 0)
                throw Failure(dir + ": cannot create folder: '" + d + "' is not writable");
            return;
        }
        auto slash = d.rfind('/');
        if (slash == std::string::npos) d.assign(1, '.');
        else d.resize(slash == 0 ? 1 : slash);
    }
}

} // namespace gran
