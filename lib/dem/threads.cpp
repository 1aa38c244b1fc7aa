#include "dem/threads.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/error.hpp"

namespace gran::dem {

namespace {
bool adaptive_threads = true;
// The engine's probes: about 40 ms of one-thread steps, at most 48 steps (N = 10 000:
// 48 steps of 0.3 ms; N = 200 000: 8 steps of 18 ms, where 48 would be almost a second).
constexpr double probe_seconds = 0.04;
} // namespace

void set_threads(int t)
{
    if (t < 1) throw UsageError("--threads must be at least 1");
    omp_set_num_threads(t);
}

void set_adaptive_threads(bool on) { adaptive_threads = on; }

StepThreads::StepThreads() { m_gov.set_probe_time(probe_seconds); }

int StepThreads::begin(std::size_t grains, int previous)
{
    const int max_threads = omp_get_max_threads();
    m_govern = adaptive_threads && max_threads > 1 && grains >= parallel_min_grains;
    if (!m_govern) return max_threads;
    m_gov.set_max(max_threads);
    const int nt = m_gov.threads();
    // A one-thread probe right after steps on more threads: end OpenMP's worker threads
    // first. Left alone, an idle worker spins for about 5 ms (GOMP's default spin count)
    // and, beside busy processes, takes the core from this thread: the probe measured
    // 640-720 us per step instead of 300 (N = 10 000), and all threads then won against
    // it. The next step on more threads starts them again (beside busy processes the
    // new worker waits about 20 ms for a core, which cuts that probe short at once).
    if (nt == 1 && previous > 1 && m_gov.probing_one()) omp_pause_resource_all(omp_pause_soft);
    m_t0 = std::chrono::steady_clock::now();
    return nt;
}

void StepThreads::end(bool timed)
{
    if (!m_govern) return;
    if (!timed) m_gov.skip();
    else m_gov.record(std::chrono::duration<double>(std::chrono::steady_clock::now() - m_t0).count());
}

void ThreadGovernor::set_max(int t)
{
    if (t < 1) t = 1;
    if (t == m_max) return;
    m_max = t;
    m_choice = 1; // so that all threads must win two probes in a row at the start too
    m_wins = 0;
    m_period = m_base_period;
    m_phase = Phase::probe_one;
    m_count = 0;
    m_len = m_probe;
    m_time_one = m_time_max = m_time_settle = 0;
}

namespace {
// All threads must beat one by this factor to be chosen: the probes are short and the
// machine noisy, and on an idle machine all threads win by far more.
constexpr double margin = 0.9;
// A one-thread probe that waited for a core this share of its time found every core taken.
// Idle machine: 0-2 % (kernel threads); beside two busy processes on two cores: about 1/3.
constexpr double busy_wait_share = 0.1;
// The settling steps of the all-threads probe may take this many one-thread probes.
constexpr double settle_allowance = 4;
} // namespace

double ThreadGovernor::runqueue_wait_seconds()
{
    // "run_ns wait_ns timeslices": the kernel's sched_info, exact to the nanosecond, where a
    // timing of a few steps would see a busy machine only through the scheduler's slices.
    std::FILE* f = std::fopen("/proc/thread-self/schedstat", "r");
    if (!f) return -1;
    unsigned long long run = 0, wait = 0;
    const bool ok = std::fscanf(f, "%llu %llu", &run, &wait) == 2;
    std::fclose(f);
    return ok ? 1e-9 * static_cast<double>(wait) : -1;
}

void ThreadGovernor::choose(int threads, bool clear)
{
    m_choice = threads;
    // One thread won clearly: the machine is busy, probe less often; narrowly: the same
    // stretch again; all won: the base stretch.
    m_period = threads > 1 ? m_base_period : clear ? std::min(2 * m_period, m_max_period) : m_period;
    m_phase = Phase::run;
    m_count = 0;
    m_time_max = 0;
    m_wins = 0;
}

void ThreadGovernor::record(double seconds)
{
    (threads() == 1 ? m_single : m_multi) += 1;
    if (m_max == 1) return;
    ++m_count;
    switch (m_phase) {
    case Phase::probe_one:
        if (m_count > m_settle) m_time_one += seconds;
        if (m_count == m_settle) m_wait_start = m_wait_clock ? m_wait_clock() : -1;
        if (m_count == m_settle + 2 && m_probe_time > 0) {
            // The probe's length from its first two counted steps (both phases use it).
            const double per_step = m_time_one / 2;
            const double want = per_step > 0 ? std::ceil(m_probe_time / per_step) : m_probe;
            const double most = std::max(4.0, static_cast<double>(m_probe - m_settle));
            m_len = m_settle + static_cast<int>(std::clamp(want, 4.0, most));
        }
        if (m_count == m_len) {
            // Every core taken (this thread waited for one): more threads would wait as well,
            // and their probe alone costs tens of ms of scheduling delays. One thread wins.
            const double waited = m_wait_start >= 0 ? m_wait_clock() - m_wait_start : -1;
            if (waited > busy_wait_share * m_time_one) {
                ++m_busy_probes;
                choose(1);
                break;
            }
            m_phase = Phase::probe_max;
            m_count = 0;
            m_time_max = m_time_settle = 0;
        }
        break;
    case Phase::probe_max:
        if (m_count <= m_settle) {
            // The workers wake up. Beside busy processes the first step waits for the woken
            // worker to get a core (21-49 ms against a 13-47 ms probe at N = 10 000); but on
            // the idle VM too it took 10-21 ms in 12 of 30 runs (against a 10.5 ms probe: the
            // host wakes the halted second vCPU), and ending the probe there ran those runs
            // on one thread. So the settling steps may take a few probes' time; the counted
            // steps decide.
            m_time_settle += seconds;
            if (m_time_settle > settle_allowance * m_time_one) choose(1);
            break;
        }
        m_time_max += seconds;
        // It cannot win; or one counted step took longer than the whole one-thread probe.
        if (seconds > m_time_one || m_time_max > m_time_one) choose(1);
        else if (m_count == m_len) {
            if (m_time_max >= margin * m_time_one) choose(1, m_time_max >= m_time_one);
            // A switch from one thread to all needs a second win in a row: beside busy
            // processes a 44-step probe is three or four scheduler slices, and all threads
            // win one by chance (then lose 1.1 to 2.5 times the time until the watchdog fires).
            else if (m_choice > 1 || ++m_wins == 2) choose(m_max);
            else {
                m_phase = Phase::probe_one;
                m_count = 0;
                m_time_one = 0;
            }
        }
        break;
    case Phase::run:
        if (m_choice > 1) {
            // Watchdog: all threads must stay faster than the one-thread probe, window by window
            // (the machine may get busy in the middle of a stretch).
            m_time_max += seconds;
            if (m_count % (m_len - m_settle) == 0) {
                // Slower than one thread: probe again. All threads stay the choice, so one
                // won probe brings them back (a rebuild or a short burst of another job
                // fires this on an idle machine; a lost probe needs two wins again).
                if (m_time_max > m_time_one) m_count = m_period;
                m_time_max = 0;
            }
        }
        if (m_count >= m_period) {
            m_phase = Phase::probe_one;
            m_count = 0;
            m_time_one = 0;
        }
        break;
    }
}

} // namespace gran::dem
