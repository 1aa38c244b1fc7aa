// Tests of lib/core: the periodic box, random numbers, the command-line layer.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "core/box.hpp"
#include "core/cli.hpp"
#include "core/error.hpp"
#include "core/random.hpp"

using namespace gran;

TEST_CASE("wrapping keeps the unwrapped coordinate and lands inside the box", "[core][box]")
{
    const double lo = -2.5, l = 5.75;
    for (double x0 : {-100.0, -2.5, 0.0, 3.25, 3.2499999999999996, 17.0, 1e4}) {
        double x = x0;
        std::int32_t image = 0;
        wrap_coordinate(x, image, lo, l);
        REQUIRE(x >= lo);
        REQUIRE(x < lo + l);
        REQUIRE(x + image * l == Approx(x0).margin(1e-9));
    }
}

TEST_CASE("the minimum image is the shortest periodic separation", "[core][box]")
{
    Box b{1, 5, -1, 2}; // 4 × 3
    Vec2 d = b.minimum_image({3.5, -2.9});
    REQUIRE(d.x == Approx(-0.5));
    REQUIRE(d.y == Approx(0.1));
}

TEST_CASE("random numbers reproduce from the seed and fill [0,1)", "[core][random]")
{
    Random a(7), b(7), c(8);
    double sum = 0;
    for (int i = 0; i < 10000; ++i) {
        double u = a.uniform();
        REQUIRE(u == b.uniform());
        REQUIRE(u >= 0);
        REQUIRE(u < 1);
        sum += u;
    }
    REQUIRE(sum / 10000 == Approx(0.5).margin(0.02)); // 5 sigma of the mean is 0.0145
    REQUIRE(a.uniform() != c.uniform());
    // First value of mt19937_64 with seed 7, independent of the library's distributions.
    Random d(7);
    REQUIRE(d.engine()() == std::mt19937_64(7)());
}

TEST_CASE("a shuffle is a permutation", "[core][random]")
{
    Random r(3);
    std::vector<int> v(100);
    for (int i = 0; i < 100; ++i) v[i] = i;
    r.shuffle(v);
    std::vector<int> seen(100, 0);
    for (int x : v) ++seen[x];
    for (int s : seen) REQUIRE(s == 1);
    int fixed = 0;
    for (int i = 0; i < 100; ++i) fixed += v[i] == i;
    REQUIRE(fixed < 10); // expected 1; 10 is far in the tail
}

TEST_CASE("numeric option lists are parsed strictly", "[core][cli]")
{
    REQUIRE(cli::parse_number_list("snap-at", "0.01,2e-3,+1") == std::vector<double>{0.01, 2e-3, 1});
    REQUIRE_THROWS_AS(cli::parse_number_list("snap-at", "0.01,,2"), UsageError);
    REQUIRE_THROWS_AS(cli::parse_number_list("snap-at", "0.01x"), UsageError);
    REQUIRE_THROWS_AS(cli::parse_number_list("snap-at", "nan"), UsageError);
    REQUIRE_THROWS_AS(cli::require_positive("n", 0), UsageError);
    REQUIRE_THROWS_AS(cli::require_non_negative("mu", -1e-9), UsageError);
}

TEST_CASE("the command-line layer maps errors to exit codes", "[core][cli]")
{
    auto run = [](std::vector<std::string> args, std::function<void()> body) {
        cli::Tool tool("t", "[X]", "test");
        double v = 1;
        tool.option("value", v, "V", "a value");
        std::vector<char*> argv;
        static std::string name = "t";
        argv.push_back(name.data());
        for (auto& a : args) argv.push_back(a.data());
        return tool.run(static_cast<int>(argv.size()), argv.data(), body);
    };
    auto nothing = [] {};
    REQUIRE(run({"--value", "2"}, nothing) == 0);
    REQUIRE(run({"--value", "x"}, nothing) == 2);
    REQUIRE(run({"--value", "1", "--value", "2"}, nothing) == 2);
    REQUIRE(run({"--bogus"}, nothing) == 2);
    REQUIRE(run({}, [] { throw InputError("f", 3, "bad"); }) == 1);
    REQUIRE(run({}, [] { throw Failure("blow-up"); }) == 1);
    REQUIRE(run({}, [] { throw UsageError("bad combination"); }) == 2);
}
