#include "io/output.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <vector>

#include "core/error.hpp"

namespace gran::io {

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
    auto slash = path.rfind('/');
    std::string dir = slash == std::string::npos ? "" : path.substr(0, slash + 1);
    std::string base = slash == std::string::npos ? path : path.substr(slash + 1);
    std::string pattern = dir + "." + base + ".tmp.XXXXXX";
    std::vector<char> buf(pattern.begin(), pattern.end());
    buf.push_back('\0');
    int fd = mkstemp(buf.data());
    if (fd < 0) throw Failure(path + ": cannot create: " + std::strerror(errno));
    fchmod(fd, 0644);
    close(fd);
    m_temp = buf.data();
    m_file.open(m_temp, binary ? std::ios::out | std::ios::binary | std::ios::trunc
                               : std::ios::out | std::ios::trunc);
    if (!m_file) {
        std::remove(m_temp.c_str());
        throw Failure(path + ": cannot open for writing");
    }
}

Output::~Output()
{
    if (!m_stdout && !m_direct && !m_committed) {
        m_file.close();
        std::remove(m_temp.c_str());
    }
}

std::ostream& Output::stream() { return m_stdout ? std::cout : m_file; }

void Output::commit()
{
    if (m_stdout) {
        std::cout.flush();
        if (!std::cout) throw Failure("write error on standard output");
        m_committed = true;
        return;
    }
    m_file.flush();
    bool ok = static_cast<bool>(m_file);
    m_file.close();
    ok = ok && !m_file.fail();
    if (m_direct) {
        if (!ok) throw Failure(m_path + ": write error");
        m_committed = true;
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
    if (std::rename(m_temp.c_str(), m_path.c_str()) != 0) {
        int err = errno;
        std::remove(m_temp.c_str());
        throw Failure(m_path + ": cannot rename into place: " + std::strerror(err));
    }
    m_committed = true;
}

} // namespace gran::io
