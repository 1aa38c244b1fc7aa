#include "core/signals.hpp"

namespace gran {

namespace {
volatile std::sig_atomic_t g_stop = 0;
extern "C" void record_stop(int sig) { g_stop = sig; }
} // namespace

void install_stop_signals()
{
    struct sigaction sa {};
    sa.sa_handler = record_stop;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = 0;
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);
}

int stop_signal() { return g_stop; }
const volatile std::sig_atomic_t* stop_flag() { return &g_stop; }

} // namespace gran
