#include "io/output.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <vector>

#include "core/error.hpp"

namespace gran::io {

namespace {

/// Folder part of a path, with its trailing '/' ("" for the current folder).
std::string folder_of(const std::string& path)
{
    auto slash = path.rfind('/');
    return slash == std::string::npos ? "" : path.substr(0, slash + 1);
}

/// NAME when file is ".NAME.tmp.XXXXXX" (six characters from mkstemp), else "".
std::string temporary_target(const std::string& file)
{
    constexpr std::size_t suffix = 11; // ".tmp.XXXXXX"
    if (file.size() < 1 + 1 + suffix || file[0] != '.') return "";
    if (file.compare(file.size() - suffix, 5, ".tmp.") != 0) return "";
    return file.substr(1, file.size() - 1 - suffix);
}

} // namespace

void remove_stale_temporaries(const std::string& dir, const std::function<bool(const std::string&)>& is_target)
{
    DIR* d = ::opendir(dir.empty() ? "." : dir.c_str());
    if (!d) return;
    std::vector<std::string> stale;
    while (const dirent* e = ::readdir(d)) {
        const std::string name = e->d_name;
        const std::string target = temporary_target(name);
        if (!target.empty() && is_target(target)) stale.push_back(name);
    }
    ::closedir(d);
    for (const auto& name : stale) {
        const std::string file = dir + name;
        // A live writer holds an exclusive lock on its temporary; a killed one released it.
        int fd = ::open(file.c_str(), O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
        if (fd < 0) continue;
        struct stat st;
        if (::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && ::flock(fd, LOCK_EX | LOCK_NB) == 0)
            ::unlink(file.c_str());
        ::close(fd);
    }
}

Output::Output(const std::string& path, bool binary) : m_path(path)
{
    if (path.empty() || path == "-") {
        m_stdout = true;
        return;
    }
    // A device or a pipe (say /dev/null, /dev/full, a fifo) is written in place:
    // renaming a temporary over it would replace the device with a file.
    struct stat st;
    if (::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode)) {
        m_direct = true;
        m_file.open(path, binary ? std::ios::out | std::ios::binary : std::ios::out);
        if (!m_file) throw Failure(path + ": cannot open for writing");
        return;
    }
    // The temporary lives in the target's folder so the rename stays on one file system.
    const std::string dir = folder_of(path);
    const std::string base = path.substr(dir.size());
    // Temporaries of this target left by a killed run go first.
    remove_stale_temporaries(dir, [&](const std::string& target) { return target == base; });
    std::string pattern = dir + "." + base + ".tmp.XXXXXX";
    std::vector<char> buf(pattern.begin(), pattern.end());
    buf.push_back('\0');
    int fd = mkstemp(buf.data());
    if (fd < 0) throw Failure(path + ": cannot create: " + std::strerror(errno));
    fchmod(fd, 0644);
    // The lock says "in use" to the stale-temporary cleanup of other runs; it lasts
    // until this object closes the descriptor (the process's death releases it too).
    ::flock(fd, LOCK_EX | LOCK_NB);
    m_lock = fd;
    m_temp = buf.data();
    m_file.open(m_temp, binary ? std::ios::out | std::ios::binary | std::ios::trunc
                               : std::ios::out | std::ios::trunc);
    if (!m_file) {
        std::remove(m_temp.c_str());
        ::close(m_lock);
        m_lock = -1;
        throw Failure(path + ": cannot open for writing");
    }
}

Output::~Output()
{
    if (!m_stdout && !m_direct && !m_committed) {
        m_file.close();
        std::remove(m_temp.c_str());
    }
    if (m_lock >= 0) ::close(m_lock);
}

std::ostream& Output::stream() { return m_stdout ? std::cout : m_file; }

void Output::finish()
{
    if (m_finished) return;
    if (m_stdout) {
        std::cout.flush();
        if (!std::cout) throw Failure("write error on standard output");
        m_finished = true;
        return;
    }
    m_file.flush();
    bool ok = static_cast<bool>(m_file);
    m_file.close();
    ok = ok && !m_file.fail();
    if (m_direct) {
        if (!ok) throw Failure(m_path + ": write error");
        m_finished = true;
        return;
    }
    if (ok) {
        // fsync so that a crash of the machine after the rename cannot expose an empty file.
        int fd = ::open(m_temp.c_str(), O_RDONLY);
        if (fd >= 0) {
            ok = ::fsync(fd) == 0;
            ::close(fd);
        }
    }
    if (!ok) {
        std::remove(m_temp.c_str());
        throw Failure(m_path + ": write error (disk full?)");
    }
    m_finished = true;
}

void Output::commit()
{
    if (m_committed) return;
    finish();
    if (!m_stdout && !m_direct && std::rename(m_temp.c_str(), m_path.c_str()) != 0) {
        int err = errno;
        std::remove(m_temp.c_str());
        throw Failure(m_path + ": cannot rename into place: " + std::strerror(err));
    }
    m_committed = true;
}

void commit_all(std::initializer_list<Output*> outputs)
{
    for (Output* o : outputs)
        if (o) o->finish();
    for (Output* o : outputs)
        if (o) o->commit();
}

} // namespace gran::io
