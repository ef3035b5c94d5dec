#pragma once

#include <functional>

namespace skyshield::util {

/// Blocks SIGINT, SIGTERM and SIGHUP in the calling thread (and so in every thread it creates afterwards) and starts
/// a thread that waits for them with sigwait and then calls `on_signal` once, outside signal context (so it
/// may lock, log and post). Call first in main, before any thread (DDS, logging) is created.
void StopOnTerminationSignals(std::function<void(int signal)> on_signal);

/// SIGHUP is a stop request too (unless the process started with it ignored, as under `nohup`): a closed terminal
/// or ssh session, and what ProcessSupervisor's children get when their supervisor dies (possibly once per thread
/// of it, so it must never count as a second request).
///
/// As StopOnTerminationSignals, but for every SIGINT, SIGTERM, SIGHUP and SIGUSR1 the process receives, for as
/// long as it lives: `on_signal` is called once per signal, in order, on the waiting thread. The services use it
/// to tell a first stop request (land) from a second SIGINT or SIGTERM, or SIGUSR1 (emergency stop). `on_signal` must stay valid for the
/// life of the process (capture shared state by value).
void HandleEveryTerminationSignal(std::function<void(int signal)> on_signal);

}  // namespace skyshield::util
