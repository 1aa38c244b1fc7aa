// The thread governor (dem/threads.hpp): it picks the faster of one and all threads from
// the step times it is given, cuts a losing probe short and probes less on a busy machine.
#include <catch2/catch.hpp>

#include <fstream>

#include "dem/threads.hpp"

using namespace gran::dem;

namespace {
/// Feed `steps` steps whose time depends on the thread count the governor asked for.
void feed(ThreadGovernor& g, int steps, double t_one, double t_all)
{
    for (int k = 0; k < steps; ++k) g.record(g.threads() == 1 ? t_one : t_all);
}
} // namespace

TEST_CASE("the governor runs on all threads when they are faster", "[dem][threads]")
{
    ThreadGovernor g(10, 2, 100);
    g.set_max(2);
    CHECK(g.threads() == 1); // probing one thread first
    feed(g, 10, 1.0, 0.5);
    CHECK(g.threads() == 2); // then all
    feed(g, 10, 1.0, 0.5);
    CHECK(g.threads() == 1); // all won once: the switch needs a second win in a row
    feed(g, 10, 1.0, 0.5);
    CHECK(g.threads() == 2);
    feed(g, 10, 1.0, 0.5);
    CHECK(g.threads() == 2); // all won twice: a stretch of 100 steps on all
    CHECK(g.period() == 100);
    feed(g, 100, 1.0, 0.5);
    CHECK(g.threads() == 1); // and the next probe
    CHECK(g.steps_single() == 20);
    CHECK(g.steps_multi() == 120);
    // while on all threads, one win per probe keeps them
    feed(g, 20, 1.0, 0.5);
    CHECK(g.threads() == 2);
    CHECK(g.steps_single() == 30);
}

TEST_CASE("one win of all threads by chance does not switch to them", "[dem][threads]")
{
    ThreadGovernor g(10, 2, 100);
    g.set_max(2);
    feed(g, 20, 1.0, 0.5); // a lucky probe: all threads win
    CHECK(g.threads() == 1);
    feed(g, 10, 1.0, 0.5); // the one-thread probe again
    feed(g, 10, 1.0, 0.95); // all threads lose the second (0.95 is not 10 % faster)
    CHECK(g.threads() == 1);
    CHECK(g.period() == 100); // narrowly: the stretch stays
    CHECK(g.steps_multi() == 20);
    feed(g, 100, 1.0, 0.95);
    CHECK(g.threads() == 1); // the next probe
    feed(g, 10, 1.0, 0.95);
    feed(g, 10, 1.0, 1.05); // all threads slower than one: a clear loss
    CHECK(g.threads() == 1);
    CHECK(g.period() == 200); // the stretch doubles
}

TEST_CASE("steps that are not timed (rebuilds) neither win nor lose a probe", "[dem][threads]")
{
    ThreadGovernor g(10, 2, 100);
    g.set_max(2);
    feed(g, 10, 1.0, 0.5); // one thread: 8 counted seconds
    feed(g, 5, 1.0, 0.5);
    g.skip(); // a rebuild in the all-threads probe: timed, its 6 s would make all threads lose
    CHECK(g.threads() == 2);
    feed(g, 5, 1.0, 0.5); // the probe's 10 timed steps: 4 s against 8
    CHECK(g.threads() == 1); // won once (the second win is needed from one thread)
    CHECK(g.steps_multi() == 11);
    CHECK(g.steps_skipped() == 1);
    feed(g, 20, 1.0, 0.5);
    REQUIRE(g.threads() == 2);
    for (int k = 0; k < 50; ++k) { // running: a rebuild every 10 steps does not fire the watchdog
        if (k % 10 == 9) g.skip();
        else g.record(0.5);
    }
    CHECK(g.threads() == 2);
    CHECK(g.steps_skipped() == 6);
}

TEST_CASE("on a busy machine the governor cuts the losing probe short and probes less often", "[dem][threads]")
{
    ThreadGovernor g(10, 2, 100, 400);
    g.set_max(2);
    feed(g, 10, 1.0, 3.0); // one thread: 8 counted seconds
    // all threads 3x slower: 2 settling steps, then 3 + 3 + 3 > 8 after the 5th step
    feed(g, 5, 1.0, 3.0);
    CHECK(g.threads() == 1);
    CHECK(g.steps_multi() == 5);
    CHECK(g.period() == 200); // doubled
    feed(g, 200 + 10 + 5, 1.0, 3.0);
    CHECK(g.period() == 400);
    feed(g, 400 + 10 + 5, 1.0, 3.0);
    CHECK(g.period() == 400); // capped
    CHECK(g.steps_multi() == 15);
    // the machine became idle again: all threads win the next two probes, back to the base stretch
    feed(g, 400 + 10 + 10 + 10 + 10, 1.0, 0.5);
    CHECK(g.threads() == 2);
    CHECK(g.period() == 100);
}

TEST_CASE("while all threads run, a machine that gets busy sends the governor back to probing", "[dem][threads]")
{
    ThreadGovernor g(10, 2, 1000);
    g.set_max(2);
    feed(g, 40, 1.0, 0.5); // probes: all threads win twice
    CHECK(g.threads() == 2);
    feed(g, 40, 1.0, 0.5); // five windows of 8 steps, each faster than one thread (4 < 8)
    CHECK(g.threads() == 2);
    feed(g, 8, 1.0, 1.5); // one window slower than the one-thread probe (12 > 8)
    CHECK(g.threads() == 1); // probing again long before the stretch of 1000 ends
    // and all threads must win by 10 %: 0.95 of one thread is not enough (a narrow loss:
    // the stretch stays)
    feed(g, 20, 1.0, 0.95);
    CHECK(g.threads() == 1);
    // having lost, all threads must win twice again (after the stretch of 1000)
    CHECK(g.period() == 1000);
    feed(g, 1000 + 20, 1.0, 0.5);
    CHECK(g.threads() == 1);
    feed(g, 20, 1.0, 0.5);
    CHECK(g.threads() == 2);
}

TEST_CASE("a catastrophically slow start of the all-threads probe ends it", "[dem][threads]")
{
    ThreadGovernor g(10, 2, 100);
    g.set_max(2);
    feed(g, 10, 1.0, 1.0);
    g.record(100.0); // a settling step that took a whole scheduling delay
    CHECK(g.threads() == 1);
    // the settling steps (the workers waking up) may take four one-thread probes (8 counted
    // seconds): a first step of twice the probe is the idle VM waking its second core
    ThreadGovernor w(10, 2, 100);
    w.set_max(2);
    feed(w, 10, 1.0, 1.0);
    w.record(17.0);
    w.record(14.0);
    CHECK(w.threads() == 2);
    feed(w, 8, 1.0, 0.5); // and the counted steps win: all threads (the first of two wins)
    feed(w, 10 + 10, 1.0, 0.5);
    CHECK(w.threads() == 2);
    CHECK(w.period() == 100);
    ThreadGovernor v(10, 2, 100);
    v.set_max(2);
    feed(v, 10, 1.0, 1.0);
    v.record(17.0);
    v.record(16.0); // 33 > 4 x 8
    CHECK(v.threads() == 1);
    CHECK(v.steps_multi() == 2);
    // one counted step longer than the whole one-thread probe ends it too
    ThreadGovernor u(10, 2, 100);
    u.set_max(2);
    feed(u, 10, 1.0, 1.0);
    feed(u, 2, 1.0, 0.5);
    u.record(9.0);
    CHECK(u.threads() == 1);
    CHECK(u.steps_multi() == 3);
    ThreadGovernor one;
    one.set_max(1);
    feed(one, 500, 1.0, 1.0);
    CHECK(one.threads() == 1);
    CHECK(one.steps_multi() == 0);
}

TEST_CASE("after one slow window of all threads, one won probe brings them back", "[dem][threads]")
{
    // An idle machine with a hiccup (a neighbour-list rebuild, a short burst of another
    // job): the watchdog sends the governor back to probing, and all threads, still the
    // choice, need to win that probe only once (needing two wins again kept N = 10 000
    // runs of 4 000 steps on one thread for most of their time on the idle machine).
    ThreadGovernor g(10, 2, 1000);
    g.set_max(2);
    feed(g, 40, 1.0, 0.5); // probes: all threads win twice
    REQUIRE(g.threads() == 2);
    feed(g, 8, 1.0, 1.5); // one slow window: probing again
    CHECK(g.threads() == 1);
    feed(g, 10, 1.0, 0.5); // the one-thread probe
    feed(g, 10, 1.0, 0.5); // all threads win it once
    CHECK(g.threads() == 2);
    CHECK(g.period() == 1000);
}

TEST_CASE("a one-thread probe that waited for a core is won by one thread without probing all", "[dem][threads]")
{
    // A fake run-queue clock: the probing thread waits `wait` seconds per step.
    double clock = 0, wait = 0;
    ThreadGovernor g(10, 2, 100, 400, [&] { return clock; });
    auto step = [&](double t_one, double t_all) {
        clock += wait;
        g.record(g.threads() == 1 ? t_one : t_all);
    };
    g.set_max(2);
    wait = 0.2; // a fifth of each 1-second step spent waiting: every core is taken
    for (int k = 0; k < 10; ++k) step(1.0, 0.5);
    CHECK(g.threads() == 1); // no all-threads probe, although all threads would win it
    CHECK(g.steps_multi() == 0);
    CHECK(g.busy_probes() == 1);
    CHECK(g.period() == 200); // a win of one thread: the stretch doubles
    for (int k = 0; k < 200; ++k) step(1.0, 0.5);
    CHECK(g.steps_multi() == 0);
    // The machine frees up (waits of 1 % are noise): all threads are probed and win twice.
    wait = 0.01;
    for (int k = 0; k < 40; ++k) step(1.0, 0.5);
    CHECK(g.threads() == 2);
    CHECK(g.busy_probes() == 1);
    CHECK(g.steps_multi() == 20);
}

TEST_CASE("without scheduler statistics the governor decides from step times alone", "[dem][threads]")
{
    ThreadGovernor g(10, 2, 100, 400, [] { return -1.0; });
    g.set_max(2);
    feed(g, 40, 1.0, 0.5);
    CHECK(g.threads() == 2);
    CHECK(g.busy_probes() == 0);
}

TEST_CASE("the run-queue clock reads this thread's scheduler statistics", "[dem][threads]")
{
    // Read independently: the second field of /proc/thread-self/schedstat, in nanoseconds.
    auto read_wait_ns = [](double& ns) {
        std::ifstream f("/proc/thread-self/schedstat");
        double run = 0;
        return static_cast<bool>(f >> run >> ns);
    };
    double before = 0, after = 0;
    const bool present = read_wait_ns(before);
    const double w = ThreadGovernor::runqueue_wait_seconds();
    if (!present) {
        CHECK(w == -1.0); // no statistics: the governor is told so, and times steps alone
    } else {
        REQUIRE(read_wait_ns(after));
        // seconds, between the two direct readings (a running total of this thread's waits)
        CHECK(w >= 1e-9 * before);
        CHECK(w <= 1e-9 * after);
        CHECK(ThreadGovernor::runqueue_wait_seconds() >= w);
    }
}

TEST_CASE("with a probe time, slow steps make short probes", "[dem][threads]")
{
    ThreadGovernor g(48, 4, 100, 400, [] { return -1.0; });
    g.set_probe_time(0.04);
    g.set_max(2);
    // Steps of 20 ms on one thread: 2 steps would do, but a probe counts at least 4.
    feed(g, 8, 0.02, 0.01);
    CHECK(g.probe_steps() == 8);
    CHECK(g.threads() == 2); // the all-threads probe began after 8 steps
    feed(g, 8 + 8 + 8, 0.02, 0.01);
    CHECK(g.threads() == 2); // won twice: running on all threads after 32 steps
    CHECK(g.steps_multi() == 16);
    CHECK(g.steps_single() == 16);
    // Fast steps (0.1 ms): the probe stays at its 48 steps.
    ThreadGovernor h(48, 4, 100, 400, [] { return -1.0; });
    h.set_probe_time(0.04);
    h.set_max(2);
    feed(h, 47, 1e-4, 5e-5);
    CHECK(h.threads() == 1);
    CHECK(h.probe_steps() == 48);
}
