#pragma once

#include <functional>

namespace skyshield::util {

/// Blocks SIGINT and SIGTERM in the calling thread (and so in every thread it creates afterwards) and starts
/// a thread that waits for them with sigwait and then calls `on_signal` once, outside signal context (so it
/// may lock, log and post). Call first in main, before any thread (DDS, logging) is created.
void StopOnTerminationSignals(std::function<void(int signal)> on_signal);

}  // namespace skyshield::util
