// Tests of the hostile-input guards of lib/core/paths and lib/io/output (issue 29): an
// output naming an input or another output, and several outputs committed together.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "core/error.hpp"
#include "core/paths.hpp"
#include "io/output.hpp"
#include "io/table.hpp"

using namespace gran;
namespace fs = std::filesystem;

namespace {

struct TempDir {
    fs::path path = fs::temp_directory_path() / ("gran-test-hostile-paths-" + std::to_string(::getpid()));
    TempDir() { fs::create_directories(path); }
    ~TempDir() { fs::remove_all(path); }
    std::string operator/(const std::string& name) const { return (path / name).string(); }
};

std::string usage_message(const std::function<void()>& f)
{
    try {
        f();
    } catch (const UsageError& e) {
        return e.what();
    }
    return "";
}

} // namespace

TEST_CASE("one file is recognised through symbolic links, hard links and spellings", "[core][paths]")
{
    TempDir d;
    std::ofstream(d / "in.txt") << "x\n";
    fs::create_symlink(d / "in.txt", d / "soft.txt");
    fs::create_hard_link(d / "in.txt", d / "hard.txt");
    fs::create_directories(d.path / "sub");
    REQUIRE(same_file(d / "in.txt", d / "soft.txt"));
    REQUIRE(same_file(d / "in.txt", d / "hard.txt"));
    REQUIRE(same_file(d / "in.txt", d / "sub/../in.txt"));
    REQUIRE(same_file(d / "missing.txt", d / "sub/../missing.txt")); // not there yet: by path
    REQUIRE(same_file(d / "new", d / "new/"));
    REQUIRE_FALSE(same_file(d / "in.txt", d / "other.txt"));
    REQUIRE_FALSE(same_file("-", "-")); // standard input and output are not files
    REQUIRE_FALSE(same_file("", ""));
}

TEST_CASE("an output naming an input or another output is refused, a rolled-on checkpoint is not",
          "[core][paths]")
{
    TempDir d;
    std::ofstream(d / "in.txt") << "x\n";
    fs::create_symlink(d / "in.txt", d / "soft.txt");
    REQUIRE(usage_message([&] { check_distinct_files({{"", d / "in.txt"}}, {{"--curve", d / "soft.txt"}}); }) ==
            "--curve names the input '" + (d / "in.txt") + "': it would be replaced");
    REQUIRE(usage_message([&] { check_distinct_files({}, {{"--a", d / "x"}, {"--b", d / "x"}}); }) ==
            "--a and --b name the same file '" + (d / "x") + "'");
    // A checkpoint resumed may be rolled on by --checkpoint, and by nothing else.
    const std::vector<NamedPath> resume{{"--resume", d / "run.ckpt", "--checkpoint"}};
    REQUIRE_NOTHROW(check_distinct_files(resume, {{"--checkpoint", d / "run.ckpt"}}));
    REQUIRE_FALSE(usage_message([&] { check_distinct_files(resume, {{"--curve", d / "run.ckpt"}}); }).empty());
    // Standard streams and devices are no collision.
    REQUIRE_NOTHROW(check_distinct_files({{"", "-"}, {"", "/dev/null"}}, {{"-o", "-"}, {"--map", "/dev/null"}}));
}

TEST_CASE("outputs committed together: a failed one leaves none of them in place", "[io][output]")
{
    TempDir d;
    {
        io::Output a(d / "a.txt"), bad("/dev/full");
        a.stream() << "complete\n";
        bad.stream() << std::string(1 << 16, 'x');
        REQUIRE_THROWS_AS(io::commit_all({&a, &bad}), Failure);
    }
    REQUIRE_FALSE(fs::exists(d / "a.txt"));
    REQUIRE(std::distance(fs::directory_iterator(d.path), fs::directory_iterator{}) == 0); // no temporary left
    {
        io::Output a(d / "a.txt"), b(d / "b.txt");
        a.stream() << "1\n";
        b.stream() << "2\n";
        io::commit_all({&a, nullptr, &b});
    }
    REQUIRE(fs::file_size(d / "a.txt") == 2);
    REQUIRE(fs::file_size(d / "b.txt") == 2);
}

TEST_CASE("tables joined with cat are one table only when their metadata agree", "[io][table]")
{
    const std::string a = "# cell 3 4\n# origin 0 0\n# x y\n1 2\n3 4\n";
    const std::string b = "# cell 3 4.5\n# origin 0 0\n# x y\n5 6\n";
    const auto same = io::parse_table(a + a, "t");
    REQUIRE(same.rows() == 4);
    REQUIRE(io::parse_table(a + "# x y\n7 8\n", "t").rows() == 3); // a repeated header alone
    try {
        io::parse_table(a + b, "t");
        FAIL("two different tables were read as one");
    } catch (const InputError& e) {
        REQUIRE(e.line == 6);
        REQUIRE(std::string(e.what()).find("'# cell'") != std::string::npos);
    }
    REQUIRE_THROWS_AS(io::parse_table(a + "# shuffle 7\n# x y\n5 6\n", "t"), InputError); // a key the first lacks
}
