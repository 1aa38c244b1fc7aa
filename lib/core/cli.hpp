// The command-line front end shared by every tool: options, --help, --version,
// --quiet, and the mapping from exceptions to messages and exit codes.
#pragma once
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace gran::cli {

/// Shortest round-trip text of a double, for help texts and messages.
std::string format_number(double v);

/// The most worker threads any tool accepts (--threads above it is a usage error).
inline constexpr int max_threads = 1024;
/// How tables are written: text (metadata lines, a '# col ...' header, space-separated
/// rows) or csv (one header row, comma-separated, no comment lines). Set once by the
/// tool's --format before its body runs; read by io::TableWriter.
enum class TableFormat { text, csv };
TableFormat table_format();
void set_table_format(TableFormat f);

class Tool {
public:
    /// name: the program name; args: the part of the usage line after the name;
    /// description: one paragraph (may contain newlines) for --help.
    Tool(std::string name, std::string args, std::string description);
    ~Tool();

    /// A valued option. names is "long" or "long,s". The current value of
    /// target is shown as the default unless show_default is false.
    void option(const std::string& names, std::string& target, const std::string& value_name,
                const std::string& help, bool show_default = true);
    void option(const std::string& names, double& target, const std::string& value_name,
                const std::string& help, bool show_default = true);
    void option(const std::string& names, int& target, const std::string& value_name,
                const std::string& help, bool show_default = true);
    void option(const std::string& names, long& target, const std::string& value_name,
                const std::string& help, bool show_default = true);
    void option(const std::string& names, std::uint64_t& target, const std::string& value_name,
                const std::string& help, bool show_default = true);
    void option(const std::string& names, std::optional<double>& target,
                const std::string& value_name, const std::string& help);
    void option(const std::string& names, std::optional<std::uint64_t>& target,
                const std::string& value_name, const std::string& help);
    void option(const std::string& names, std::optional<std::string>& target,
                const std::string& value_name, const std::string& help);
    /// An option that may be given several times, values collected in order.
    void option(const std::string& names, std::vector<std::string>& target,
                const std::string& value_name, const std::string& help);
    /// A switch without a value.
    void flag(const std::string& names, bool& target, const std::string& help);

    /// An option naming an output file ("" or "-": standard output). Before the tool's
    /// body runs, its folder must exist and be writable, and it may name neither another
    /// output nor an input (a positional input or an input_file_option).
    void output_file_option(const std::string& names, std::string& target, const std::string& value_name,
                            const std::string& help);

    /// An option naming an input file: no output option may name the same file (it would
    /// be replaced), except the output option rewritable_by (say a checkpoint resumed
    /// and rolled on in place).
    void input_file_option(const std::string& names, std::string& target, const std::string& value_name,
                           const std::string& help, const std::string& rewritable_by = "");

    /// Shared spellings, declared once here so every tool agrees.
    /// -o, --output FILE; for a tool whose output is a table (table = true) also
    /// --format text|csv, which sets table_format() for every table the tool writes.
    void output_option(std::string& target, bool table = true);
    void seed_option(std::uint64_t& target);   // --seed S
    void threads_option(int& target);          // --threads T, 0 <= T <= max_threads

    /// One positional argument. When it is an input and is left at "-" while
    /// standard input is a terminal, the tool stops with a usage error instead of hanging.
    void positional(const std::string& name, std::string& target, bool is_input = true);
    /// All remaining positional arguments (at least min_count of them).
    void positionals(const std::string& name, std::vector<std::string>& target,
                     std::size_t min_count = 1, bool is_input = true);

    /// A line for the Examples section of --help.
    void example(const std::string& line);
    /// Extra text printed after the options (column lists, conventions).
    void epilog(const std::string& text);

    /// True when --quiet was given.
    bool quiet() const { return m_quiet; }
    /// True when progress should be shown: standard error is a terminal and not --quiet.
    bool progress() const;
    const std::string& name() const { return m_name; }
    /// A one-line note on standard error ("TOOL: text"), unless --quiet.
    void message(const std::string& text) const;
    /// Rewrite the progress line on standard error (only when progress() is true);
    /// progress_done() ends it with a newline.
    void progress_line(const std::string& text);
    void progress_done();

    /// Parse, run body, map exceptions to messages; returns the exit status.
    int run(int argc, char** argv, const std::function<void()>& body);

    /// The help text (what --help prints).
    std::string help_text() const;

private:
    struct Impl;
    std::unique_ptr<Impl> m_impl;
    std::string m_name, m_args, m_description;
    bool m_quiet = false;
    bool m_progress_open = false;
    void add(const std::string& names, const std::string& value_name, const std::string& help,
             const std::string& default_text, std::function<void(const std::string&)> set);
};

/// Throw a UsageError unless cond holds.
void require(bool cond, const std::string& message);
/// Throw a UsageError naming --option unless value > 0 (and finite).
void require_positive(const std::string& option, double value);
/// Throw a UsageError naming --option unless value >= 0 (and finite).
void require_non_negative(const std::string& option, double value);
/// Parse a comma-separated list of doubles ("0.001,0.002"); throws UsageError naming the option.
std::vector<double> parse_number_list(const std::string& option, const std::string& text);

} // namespace gran::cli
