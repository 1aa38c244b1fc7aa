// Command-line layer over Boost.Program_options. Values are taken as strings and
// converted here with strict, locale-independent parsing, so that "1e-3x" or
// "nan" is a usage error naming the option rather than a silent truncation.
#include "core/cli.hpp"

#include <unistd.h>

#include <boost/program_options.hpp>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <new>

#include "core/error.hpp"
#include "core/paths.hpp"

#ifndef GRAN_VERSION
#define GRAN_VERSION "0.1.0"
#endif

namespace po = boost::program_options;

namespace gran::cli {

std::string format_number(double v)
{
    char buf[64];
    auto r = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, r.ptr);
}

namespace {
TableFormat g_table_format = TableFormat::text;
} // namespace

TableFormat table_format() { return g_table_format; }
void set_table_format(TableFormat f) { g_table_format = f; }

namespace {

template <class T> T parse_value(const std::string& option, const std::string& text)
{
    T v{};
    const char* b = text.data();
    const char* e = b + text.size();
    if (!text.empty() && *b == '+') ++b;
    auto r = std::from_chars(b, e, v);
    if (r.ec != std::errc() || r.ptr != e || text.empty())
        throw UsageError("invalid value '" + text + "' for --" + option);
    if constexpr (std::is_floating_point_v<T>) {
        if (!std::isfinite(v)) throw UsageError("invalid value '" + text + "' for --" + option);
    }
    return v;
}

std::string long_name(const std::string& names) { return names.substr(0, names.find(',')); }

/// The output options before any work: one naming an input or another output is a
/// usage error (paths.hpp); a missing or unwritable folder is an error now, not after a
/// long run.
void check_outputs(const std::vector<NamedPath>& inputs, const std::vector<NamedPath>& outputs)
{
    check_distinct_files(inputs, outputs);
    for (const auto& out : outputs) check_writable(out.path);
}

} // namespace

struct Tool::Impl {
    struct Entry {
        std::string names, value_name, help, default_text;
        std::function<void(const std::string&)> set; // null for flags
        bool* flag = nullptr;
    };
    struct Positional {
        std::string name;
        std::string* single = nullptr;
        std::vector<std::string>* many = nullptr;
        std::size_t min_count = 0;
        bool is_input = true;
    };
    std::vector<Entry> entries;
    std::vector<Positional> positionals;
    std::vector<std::string> examples;
    std::string epilog;
    std::vector<std::pair<std::string, std::string*>> outputs; ///< long option name, target
    struct InputOption {
        std::string name, rewritable_by;
        std::string* target;
    };
    std::vector<InputOption> inputs; ///< options naming an input file
    std::string table_format = "text";                         ///< --format, when declared
};

Tool::Tool(std::string name, std::string args, std::string description)
    : m_impl(std::make_unique<Impl>()), m_name(std::move(name)), m_args(std::move(args)),
      m_description(std::move(description))
{
}

Tool::~Tool() = default;

void Tool::add(const std::string& names, const std::string& value_name, const std::string& help,
               const std::string& default_text, std::function<void(const std::string&)> set)
{
    m_impl->entries.push_back({names, value_name, help, default_text, std::move(set), nullptr});
}

void Tool::option(const std::string& names, std::string& target, const std::string& value_name,
                  const std::string& help, bool show_default)
{
    add(names, value_name, help, show_default && !target.empty() ? target : "",
        [&target](const std::string& s) { target = s; });
}

#define GRAN_NUMERIC_OPTION(T, FORMAT)                                                            \
    void Tool::option(const std::string& names, T& target, const std::string& value_name,        \
                      const std::string& help, bool show_default)                                \
    {                                                                                             \
        std::string opt = long_name(names);                                                       \
        add(names, value_name, help, show_default ? FORMAT(target) : "",                          \
            [&target, opt](const std::string& s) { target = parse_value<T>(opt, s); });          \
    }
GRAN_NUMERIC_OPTION(double, format_number)
GRAN_NUMERIC_OPTION(int, std::to_string)
GRAN_NUMERIC_OPTION(long, std::to_string)
GRAN_NUMERIC_OPTION(std::uint64_t, std::to_string)
#undef GRAN_NUMERIC_OPTION

void Tool::option(const std::string& names, std::optional<double>& target,
                  const std::string& value_name, const std::string& help)
{
    std::string opt = long_name(names);
    add(names, value_name, help, target ? format_number(*target) : "",
        [&target, opt](const std::string& s) { target = parse_value<double>(opt, s); });
}

void Tool::option(const std::string& names, std::optional<std::uint64_t>& target,
                  const std::string& value_name, const std::string& help)
{
    std::string opt = long_name(names);
    add(names, value_name, help, target ? std::to_string(*target) : "",
        [&target, opt](const std::string& s) { target = parse_value<std::uint64_t>(opt, s); });
}

void Tool::option(const std::string& names, std::optional<std::string>& target,
                  const std::string& value_name, const std::string& help)
{
    add(names, value_name, help, target ? *target : "",
        [&target](const std::string& s) { target = s; });
}

void Tool::option(const std::string& names, std::vector<std::string>& target,
                  const std::string& value_name, const std::string& help)
{
    add(names, value_name, help + " (repeatable)", "",
        [&target](const std::string& s) { target.push_back(s); });
}

void Tool::flag(const std::string& names, bool& target, const std::string& help)
{
    m_impl->entries.push_back({names, "", help, "", nullptr, &target});
}

void Tool::output_file_option(const std::string& names, std::string& target, const std::string& value_name,
                              const std::string& help)
{
    option(names, target, value_name, help);
    m_impl->outputs.emplace_back(long_name(names), &target);
}

void Tool::input_file_option(const std::string& names, std::string& target, const std::string& value_name,
                             const std::string& help, const std::string& rewritable_by)
{
    option(names, target, value_name, help);
    m_impl->inputs.push_back({long_name(names), rewritable_by, &target});
}

void Tool::output_option(std::string& target, bool table)
{
    output_file_option("output,o", target, "FILE", "write to FILE atomically (default: standard output)");
    if (table)
        option("format", m_impl->table_format, "FORMAT",
               "tables as text (metadata lines, '# col ...' header) or csv (one header row,\n"
               "comma-separated, no comment lines)");
}

void Tool::seed_option(std::uint64_t& target)
{
    option("seed", target, "S", "random seed");
}

void Tool::threads_option(int& target)
{
    // Bounded here for every tool: a thread each costs a stack, and 100 000 of them ended
    // in SIGSEGV (OpenMP) or std::system_error (std::thread) instead of a message.
    add("threads", "T", "worker threads (results do not depend on T; at most " + std::to_string(max_threads) + ")",
        std::to_string(target), [&target](const std::string& s) {
            const int v = parse_value<int>("threads", s);
            if (v < 0) throw UsageError("--threads must not be negative (got " + s + ")");
            if (v > max_threads)
                throw UsageError("--threads must be at most " + std::to_string(max_threads) + " (got " + s + ")");
            target = v;
        });
}

void Tool::positional(const std::string& name, std::string& target, bool is_input)
{
    m_impl->positionals.push_back({name, &target, nullptr, 0, is_input});
}

void Tool::positionals(const std::string& name, std::vector<std::string>& target,
                       std::size_t min_count, bool is_input)
{
    m_impl->positionals.push_back({name, nullptr, &target, min_count, is_input});
}

void Tool::example(const std::string& line) { m_impl->examples.push_back(line); }
void Tool::epilog(const std::string& text) { m_impl->epilog = text; }

bool Tool::progress() const { return !m_quiet && isatty(STDERR_FILENO); }

void Tool::message(const std::string& text) const
{
    if (m_quiet) return;
    std::cout.flush();
    std::cerr << m_name << ": " << text << "\n";
}

void Tool::progress_line(const std::string& text)
{
    if (!progress()) return;
    std::cerr << "\r" << m_name << ": " << text << "\033[K" << std::flush;
    m_progress_open = true;
}

void Tool::progress_done()
{
    if (m_progress_open) std::cerr << "\n" << std::flush;
    m_progress_open = false;
}

std::string Tool::help_text() const
{
    std::ostringstream out;
    out << "Usage: " << m_name << " " << m_args << "\n" << m_description << "\n\nOptions:\n";
    std::vector<std::pair<std::string, std::string>> rows;
    for (const auto& e : m_impl->entries) {
        std::string left;
        auto comma = e.names.find(',');
        if (comma != std::string::npos)
            left = "  -" + e.names.substr(comma + 1) + ", --" + e.names.substr(0, comma);
        else
            left = "      --" + e.names;
        if (!e.value_name.empty()) left += " " + e.value_name;
        std::string right = e.help;
        if (!e.default_text.empty()) right += " [" + e.default_text + "]";
        rows.emplace_back(left, right);
    }
    rows.emplace_back("  -q, --quiet", "no progress or summary on standard error");
    rows.emplace_back("      --help", "show this help and exit");
    rows.emplace_back("      --version", "show the version and exit");
    std::size_t width = 0;
    for (const auto& r : rows) width = std::max(width, r.first.size());
    width = std::min<std::size_t>(width, 32);
    for (const auto& r : rows) {
        out << r.first;
        if (r.first.size() >= width)
            out << "\n" << std::string(width + 2, ' ');
        else
            out << std::string(width + 2 - r.first.size(), ' ');
        out << r.second << "\n";
    }
    if (!m_impl->epilog.empty()) out << "\n" << m_impl->epilog << "\n";
    if (!m_impl->examples.empty()) {
        out << "\nExample" << (m_impl->examples.size() > 1 ? "s" : "") << ":\n";
        for (const auto& e : m_impl->examples) out << "  " << e << "\n";
    }
    return out.str();
}

int Tool::run(int argc, char** argv, const std::function<void()>& body)
{
    auto usage_failure = [&](const std::string& message) {
        std::cout.flush();
        std::cerr << m_name << ": " << message << "\n"
                  << "Try '" << m_name << " --help' for more information.\n";
        return 2;
    };
    try {
        po::options_description desc;
        for (const auto& e : m_impl->entries) {
            if (e.flag)
                desc.add_options()(e.names.c_str(), po::bool_switch(e.flag));
            else
                desc.add_options()(e.names.c_str(), po::value<std::vector<std::string>>());
        }
        bool help = false, version = false;
        desc.add_options()("quiet,q", po::bool_switch(&m_quiet))("help", po::bool_switch(&help))(
            "version", po::bool_switch(&version));
        desc.add_options()("__positional", po::value<std::vector<std::string>>());
        po::positional_options_description pos;
        pos.add("__positional", -1);
        po::variables_map vm;
        po::store(po::command_line_parser(argc, argv)
                      .options(desc)
                      .positional(pos)
                      .style(po::command_line_style::default_style &
                             ~po::command_line_style::allow_guessing)
                      .run(),
                  vm);
        po::notify(vm);
        if (help) {
            std::cout << help_text();
            std::cout.flush();
            return std::cout ? 0 : 1;
        }
        if (version) {
            std::cout << m_name << " (gran) " << GRAN_VERSION << "\n";
            std::cout.flush();
            return 0;
        }
        for (const auto& e : m_impl->entries) {
            if (e.flag) continue;
            std::string key = long_name(e.names);
            if (!vm.count(key)) continue;
            const auto& values = vm[key].as<std::vector<std::string>>();
            bool repeatable = e.help.size() >= 12 && e.help.compare(e.help.size() - 12, 12, "(repeatable)") == 0;
            if (values.size() > 1 && !repeatable)
                throw UsageError("option --" + key + " given more than once");
            for (const auto& v : values) e.set(v);
        }
        std::vector<std::string> args;
        if (vm.count("__positional")) args = vm["__positional"].as<std::vector<std::string>>();
        std::size_t k = 0;
        bool reads_stdin = false;
        for (auto& p : m_impl->positionals) {
            if (p.single) {
                if (k < args.size()) *p.single = args[k++];
                if (p.is_input && *p.single == "-") reads_stdin = true;
            } else {
                while (k < args.size()) p.many->push_back(args[k++]);
                if (p.many->size() < p.min_count)
                    throw UsageError("expected at least " + std::to_string(p.min_count) + " " +
                                     p.name + " argument" + (p.min_count > 1 ? "s" : ""));
                if (p.is_input)
                    for (const auto& a : *p.many)
                        if (a == "-") reads_stdin = true;
            }
        }
        if (k < args.size()) throw UsageError("unexpected argument '" + args[k] + "'");
        if (reads_stdin && isatty(STDIN_FILENO))
            throw UsageError("no input file given and standard input is a terminal");
        std::vector<NamedPath> inputs, outputs;
        for (const auto& p : m_impl->positionals) {
            if (!p.is_input) continue;
            if (p.single) inputs.push_back({"", *p.single});
            else
                for (const auto& a : *p.many) inputs.push_back({"", a});
        }
        for (const auto& in : m_impl->inputs)
            inputs.push_back({"--" + in.name, *in.target, in.rewritable_by.empty() ? "" : "--" + in.rewritable_by});
        for (const auto& [name, path] : m_impl->outputs) outputs.push_back({"--" + name, *path});
        check_outputs(inputs, outputs);
        if (m_impl->table_format == "csv") set_table_format(TableFormat::csv);
        else if (m_impl->table_format == "text") set_table_format(TableFormat::text);
        else throw UsageError("--format must be 'text' or 'csv', not '" + m_impl->table_format + "'");

        body();
        progress_done();

        std::cout.flush();
        if (!std::cout || std::fflush(stdout) != 0 || std::ferror(stdout)) {
            std::cerr << m_name << ": write error\n";
            return 1;
        }
        return 0;
    } catch (const po::error& e) {
        progress_done();
        return usage_failure(e.what());
    } catch (const UsageError& e) {
        return usage_failure(e.what());
    } catch (const Interrupted& e) {
        progress_done();
        std::cout.flush();
        std::cerr << m_name << ": " << e.what() << "\n";
        return 128 + e.signal;
    } catch (const InputError& e) {
        progress_done();
        std::cout.flush();
        std::cerr << m_name << ": " << e.located() << "\n";
    } catch (const Failure& e) {
        progress_done();
        std::cout.flush();
        std::cerr << m_name << ": " << e.what() << "\n";
    } catch (const std::bad_alloc&) {
        std::cerr << m_name << ": out of memory\n";
    } catch (const std::exception& e) {
        std::cout.flush();
        std::cerr << m_name << ": " << e.what() << "\n";
    }
    return 1;
}

void require(bool cond, const std::string& message)
{
    if (!cond) throw UsageError(message);
}

void require_positive(const std::string& option, double value)
{
    if (!(value > 0) || !std::isfinite(value))
        throw UsageError("--" + option + " must be positive (got " + format_number(value) + ")");
}

void require_non_negative(const std::string& option, double value)
{
    if (!(value >= 0) || !std::isfinite(value))
        throw UsageError("--" + option + " must not be negative (got " + format_number(value) + ")");
}

std::vector<double> parse_number_list(const std::string& option, const std::string& text)
{
    std::vector<double> out;
    std::size_t start = 0;
    while (start <= text.size()) {
        std::size_t end = text.find(',', start);
        if (end == std::string::npos) end = text.size();
        out.push_back(parse_value<double>(option, text.substr(start, end - start)));
        start = end + 1;
    }
    return out;
}

} // namespace gran::cli
