// Atomic output: a named file is written to a temporary beside it and renamed
// into place by commit(), so a failed or killed run never leaves a partial file.
#pragma once
#include <fstream>
#include <ostream>
#include <string>
#include <functional>
#include <initializer_list>

namespace gran::io {

class Output {
public:
    /// path "" or "-" means standard output; otherwise FILE is created atomically.
    explicit Output(const std::string& path, bool binary = false);
    ~Output(); // removes the temporary unless committed
    Output(const Output&) = delete;
    Output& operator=(const Output&) = delete;

    std::ostream& stream();
    /// Flush, check for write errors (throws Failure naming the file) and fsync: the
    /// file is complete but not yet in place. Done by commit() when not called before.
    void finish();
    /// finish(), then rename into place.
    void commit();
    const std::string& path() const { return m_path; }

private:
    std::string m_path, m_temp;
    std::ofstream m_file;
    int m_lock = -1; ///< descriptor holding the lock that marks the temporary as in use
    bool m_stdout = false, m_direct = false, m_finished = false, m_committed = false;
};

/// Remove the temporaries ".NAME.tmp.XXXXXX" in folder dir (with a trailing '/', or "")
/// left by a killed writer, for every NAME that keep_name accepts. A temporary whose
/// writer is alive holds a lock and is left alone.
void remove_stale_temporaries(const std::string& dir, const std::function<bool(const std::string&)>& is_target);

/// Commit several outputs of one run: every one is finished (complete, checked, synced)
/// before any is renamed into place, so a failed one leaves none of them behind (a null
/// pointer is an output not asked for).
void commit_all(std::initializer_list<Output*> outputs);

/// Write a whole file atomically from a callback that fills the stream.
template <class F> void write_atomically(const std::string& path, F&& fill, bool binary = false)
{
    Output out(path, binary);
    fill(out.stream());
    out.commit();
}

} // namespace gran::io
