#include "core/paths.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "core/error.hpp"

namespace gran {

namespace {

/// Folder part of a path, with its trailing '/' ("" for the current folder).
std::string folder_of_path(const std::string& path)
{
    auto slash = path.rfind('/');
    return slash == std::string::npos ? "" : path.substr(0, slash + 1);
}

/// A path that names a file which may be replaced: not standard input or output, not an
/// existing device, pipe or folder.
bool names_plain_file(const std::string& path)
{
    if (path.empty() || path == "-") return false;
    struct stat st;
    return ::stat(path.c_str(), &st) != 0 || S_ISREG(st.st_mode);
}

} // namespace

bool same_file(const std::string& a, const std::string& b)
{
    if (a.empty() || a == "-" || b.empty() || b == "-") return false;
    if (a == b) return true;
    // "s/" and "s" name one folder, also when it does not exist yet.
    auto trimmed = [](std::string p) {
        while (p.size() > 1 && p.back() == '/') p.pop_back();
        return p;
    };
    if (a.back() == '/' || b.back() == '/') return same_file(trimmed(a), trimmed(b));
    struct stat sa, sb;
    if (::stat(a.c_str(), &sa) == 0 && ::stat(b.c_str(), &sb) == 0) return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
    namespace fs = std::filesystem;
    std::error_code e1, e2, e3, e4;
    // weakly_canonical leaves a relative path to a missing file relative: absolute first.
    const auto ca = fs::weakly_canonical(fs::absolute(a, e1), e2), cb = fs::weakly_canonical(fs::absolute(b, e3), e4);
    return !e1 && !e2 && !e3 && !e4 && ca == cb;
}

void check_distinct_files(const std::vector<NamedPath>& inputs, const std::vector<NamedPath>& outputs)
{
    for (std::size_t k = 0; k < outputs.size(); ++k) {
        const NamedPath& out = outputs[k];
        if (!names_plain_file(out.path)) continue;
        for (std::size_t m = 0; m < k; ++m)
            if (names_plain_file(outputs[m].path) && same_file(out.path, outputs[m].path))
                throw UsageError(outputs[m].what + " and " + out.what + " name the same file '" + out.path + "'");
        for (const NamedPath& in : inputs)
            if (in.rewritable_by != out.what && names_plain_file(in.path) && same_file(out.path, in.path))
                throw UsageError(out.what + " names the input '" + in.path + "'" +
                                 (in.what.empty() ? "" : " (" + in.what + ")") + ": it would be replaced");
    }
}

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
