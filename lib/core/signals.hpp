// Stop requests from SIGINT/SIGTERM as a flag that long loops poll, so a run can
// save a checkpoint and leave cleanly. Only tools install the handlers.
#pragma once
#include <csignal>

namespace gran {

/// Install handlers for SIGINT and SIGTERM that only record the signal number.
void install_stop_signals();
/// The signal received since install_stop_signals() (0 if none).
int stop_signal();
/// Address of the flag, for library loops that take a `const volatile std::sig_atomic_t*`.
const volatile std::sig_atomic_t* stop_flag();

} // namespace gran
