// Atomic output: a named file is written to a temporary beside it and renamed
// into place by commit(), so a failed or killed run never leaves a partial file.
#pragma once
#include <fstream>
#include <ostream>
#include <string>
#include <functional>

namespace gran::io {

class Output {
public:
    /// path "" or "-" means standard output; otherwise FILE is created atomically.
    explicit Output(const std::string& path, bool binary = false);
    ~Output(); // removes the temporary unless committed
    Output(const Output&) = delete;
    Output& operator=(const Output&) = delete;

    std::ostream& stream();
    /// Flush, check for write errors (throws Failure naming the file), fsync and rename.
    void commit();
    const std::string& path() const { return m_path; }

private:
    std::string m_path, m_temp;
    std::ofstream m_file;
    int m_lock = -1; ///< descriptor holding the lock that marks the temporary as in use
    bool m_stdout = false, m_direct = false, m_committed = false;
};

/// Remove the temporaries ".NAME.tmp.XXXXXX" in folder dir (with a trailing '/', or "")
/// left by a killed writer, for every NAME that keep_name accepts. A temporary whose
/// writer is alive holds a lock and is left alone.
void remove_stale_temporaries(const std::string& dir, const std::function<bool(const std::string&)>& is_target);

/// Write a whole file atomically from a callback that fills the stream.
template <class F> void write_atomically(const std::string& path, F&& fill, bool binary = false)
{
    Output out(path, binary);
    fill(out.stream());
    out.commit();
}

} // namespace gran::io
