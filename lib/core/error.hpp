// Error types thrown by the library; the command-line layer maps them to
// messages and exit codes (see cli.hpp). The library itself never exits.
#pragma once
#include <cstddef>
#include <stdexcept>
#include <string>

namespace gran {

/// A bad command line: unknown option, missing argument, value out of range (exit 2).
struct UsageError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

/// Bad data in an input file; line 0 means "no particular line" (exit 1).
struct InputError : std::runtime_error {
    InputError(std::string file, std::size_t line, const std::string& what)
        : std::runtime_error(what), file(std::move(file)), line(line) {}
    std::string file;
    std::size_t line;
    /// "FILE:LINE: what" or "FILE: what".
    std::string located() const;
};

/// A computation that cannot finish: blow-up, no overlap, failed write (exit 1).
struct Failure : std::runtime_error {
    using std::runtime_error::runtime_error;
};

/// The run was stopped by a signal (SIGINT, SIGTERM) after saving what it could;
/// the command-line layer prints the message and exits with 128 + signal.
struct Interrupted : std::runtime_error {
    Interrupted(int signal, const std::string& what) : std::runtime_error(what), signal(signal) {}
    int signal;
};

/// Display name of an input path ("-" is shown as "<stdin>").
inline std::string display_name(const std::string& path) { return path == "-" ? "<stdin>" : path; }

inline std::string InputError::located() const
{
    std::string s = display_name(file);
    if (line > 0) {
        s += ':';
        s += std::to_string(line);
    }
    s += ": ";
    s += what();
    return s;
}

} // namespace gran
