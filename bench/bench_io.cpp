// Benchmark: read and write a 45 000-grain configuration in both formats
// (median wall time of repeated runs). Usage: bench_io [N] [REPEATS]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "core/random.hpp"
#include "io/config.hpp"
#include "io/output.hpp"

using clock_type = std::chrono::steady_clock;

template <class F> double median_ms(int repeats, F&& f)
{
    std::vector<double> t;
    for (int r = 0; r < repeats; ++r) {
        auto a = clock_type::now();
        f();
        t.push_back(std::chrono::duration<double, std::milli>(clock_type::now() - a).count());
    }
    std::sort(t.begin(), t.end());
    return t[t.size() / 2];
}

int main(int argc, char** argv)
{
    std::size_t n = argc > 1 ? std::strtoul(argv[1], nullptr, 10) : 45000;
    int repeats = argc > 2 ? std::atoi(argv[2]) : 21;
    gran::Random rng(1);
    gran::io::Configuration c;
    c.box = {0, 190, 0, 190};
    c.has_images = c.has_velocities = true;
    c.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        c.id[i] = static_cast<std::int64_t>(i + 1);
        c.x[i] = rng.uniform(0, 190);
        c.y[i] = rng.uniform(0, 190);
        c.radius[i] = rng.uniform(0.5, 1.5);
        c.vx[i] = rng.uniform(-1, 1);
        c.vy[i] = rng.uniform(-1, 1);
        c.omega[i] = rng.uniform(-1, 1);
    }
    char dir_template[] = "/tmp/gran-bench-XXXXXX";
    std::string dir = mkdtemp(dir_template);
    std::printf("# N %zu repeats %d\n# format operation median_ms\n", n, repeats);
    for (auto [name, fmt, ext] : {std::tuple{"binary", gran::io::ConfigFormat::binary, ".gran"},
                                  std::tuple{"text", gran::io::ConfigFormat::text, ".dump"}}) {
        std::string path = dir + "/c" + ext;
        double w = median_ms(repeats, [&] { gran::io::write_configuration(path, c, fmt); });
        std::size_t got = 0;
        double r = median_ms(repeats, [&] { got += gran::io::read_configuration(path).size(); });
        std::printf("%s write %.3f\n%s read %.3f\n", name, w, name, r);
        std::remove(path.c_str());
        if (got != n * repeats) return 1;
    }
    std::remove(dir.c_str());
    return 0;
}
