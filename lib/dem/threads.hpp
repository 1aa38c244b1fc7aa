// Thread count of the engine's parallel loops, chosen from measurement: results are
// bit-identical for any thread count (docs/dem.md), so the engine may run a step on one
// thread or on all of them, whichever is faster right now. On an idle machine that is
// all of them; beside busy processes a thread that waits at a barrier for a descheduled
// partner makes every step pay a scheduling delay, and one thread is faster.
#pragma once
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>

namespace gran::dem {

/// Below this many grains the engine runs serially, whatever --threads says: the threads
/// cost more than they bring (and spin-waiting threads on a busy machine cost a lot). The
/// results are the same either way.
inline constexpr std::size_t parallel_min_grains = 2048;

/// Number of OpenMP threads used by the engine (results do not depend on it); t >= 1.
void set_threads(int t);
/// On (the default): each System runs its steps on one thread or on all, whichever its
/// ThreadGovernor measures to be faster; off: always on all.
void set_adaptive_threads(bool on);


/// Probes one thread for a few steps, then all threads, and runs the faster for a
/// stretch before probing again. A probe of all threads stops as soon as it cannot win
/// (the time of its counted steps already exceeds the one-thread probe's, or its settling
/// steps, the workers waking up, took four such probes), so a busy machine costs little;
/// all threads must beat one by 10 % to be chosen, in two probes in a row when one thread
/// ran before (a probe is a few scheduler slices long: beside busy processes all threads
/// win one by chance), and while they run each window of probe - settle steps must stay
/// faster than the one-thread probe, or the governor probes again at once. Each time one
/// thread wins clearly (all threads slower than one, or every core taken) the stretch
/// doubles (up to max_period), so the probes become rare while the machine stays busy; a
/// narrow loss (all threads faster, but not by 10 %) keeps it: on an idle machine that is
/// a disturbed probe, and a doubled stretch would run thousands of steps on one thread. A one-thread probe during which the calling thread waited for
/// a core more than a tenth of the time (every core is taken) is won by one thread
/// without probing all: more threads there only wait too (see runqueue_wait_seconds).
/// Pure bookkeeping: the caller times the steps.
class ThreadGovernor {
public:
    /// The calling thread's total time spent waiting for a core, in seconds, or a
    /// negative value when the system does not say.
    using WaitClock = std::function<double()>;

    /// probe: steps per probe, the first `settle` of each not counted (threads waking up);
    /// period: steps run with the winner before probing again; wait_clock: see WaitClock
    /// (the default reads the kernel's scheduler statistics; tests give their own).
    explicit ThreadGovernor(int probe = 48, int settle = 4, int period = 2000, int max_period = 64000,
                            WaitClock wait_clock = runqueue_wait_seconds)
        : m_probe(probe), m_settle(settle), m_base_period(period), m_max_period(max_period), m_period(period),
          m_wait_clock(std::move(wait_clock)) {}

    /// Linux: the calling thread's run-queue delay (/proc/thread-self/schedstat, second
    /// field); -1 where that file does not exist.
    static double runqueue_wait_seconds();

    /// Probes as long as this many seconds of one-thread steps, within [settle + 4, probe]
    /// steps (0, the default: always `probe` steps). With large systems a step takes
    /// milliseconds, and four probes of 48 steps before the first switch would be seconds.
    void set_probe_time(double seconds) { m_probe_time = seconds; }
    /// Steps of the current probe.
    int probe_steps() const { return m_len; }
    /// The most threads to use (>= 1); a change restarts the measurement.
    void set_max(int t);
    int max() const { return m_max; }
    /// Threads for the coming step.
    int threads() const { return m_phase == Phase::probe_one ? 1 : m_phase == Phase::run ? m_choice : m_max; }
    /// True during the one-thread probe.
    bool probing_one() const { return m_phase == Phase::probe_one; }
    /// The wall time of the step just done with threads().
    void record(double seconds);
    /// A step done with threads() whose time says nothing about the thread counts (it
    /// rebuilt the neighbour list: a few ms at N = 10 000, serial in part, which in a
    /// 44-step probe of all threads turned a win into a loss). Counted, not timed: the
    /// current probe or watchdog window takes one more step.
    void skip() { (threads() == 1 ? m_single : m_multi) += 1; ++m_skipped; }
    /// Steps passed to skip() so far.
    std::int64_t steps_skipped() const { return m_skipped; }
    /// Steps run on one thread / on max() threads so far (for reports and tests).
    std::int64_t steps_single() const { return m_single; }
    std::int64_t steps_multi() const { return m_multi; }
    /// Steps of the current stretch between probes.
    int period() const { return m_period; }
    /// One-thread probes that found every core taken (all threads then not probed).
    std::int64_t busy_probes() const { return m_busy_probes; }

private:
    enum class Phase { probe_one, probe_max, run };
    void choose(int threads, bool clear = true);
    int m_probe, m_settle, m_base_period, m_max_period, m_period;
    int m_len = m_probe;        ///< steps of the current probe (see set_probe_time)
    double m_probe_time = 0;
    int m_max = 1, m_choice = 1;
    Phase m_phase = Phase::probe_one;
    int m_count = 0, m_wins = 0;
    double m_time_one = 0, m_time_max = 0, m_time_settle = 0;
    std::int64_t m_single = 0, m_multi = 0, m_busy_probes = 0, m_skipped = 0;
    WaitClock m_wait_clock;
    double m_wait_start = -1; ///< the wait clock when the one-thread probe's counted steps began
};

/// The engine's use of its governor, around each time step: begin() gives the threads for
/// the step (all that OpenMP may use; or, adaptive and at least parallel_min_grains grains,
/// the governor's choice, with OpenMP's idle workers ended before a one-thread probe that
/// follows steps on more threads), end() records the step's wall time (or, for a step that
/// rebuilt the neighbour list, only counts it: ThreadGovernor::skip).
class StepThreads {
public:
    StepThreads();
    /// grains: the system's size; previous: the threads its last parallel loops ran on.
    int begin(std::size_t grains, int previous);
    /// timed: false for a step whose time is not that of an ordinary step (a rebuild).
    void end(bool timed = true);
    const ThreadGovernor& governor() const { return m_gov; }

private:
    ThreadGovernor m_gov;
    bool m_govern = false;
    std::chrono::steady_clock::time_point m_t0;
};

} // namespace gran::dem
