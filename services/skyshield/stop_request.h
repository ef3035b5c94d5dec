#pragma once

#include <sys/types.h>

namespace skyshield::cli {

/// The operator's stop request for the commands that run services as child processes (`up`, `fly --stack dds`,
/// `experiment`), as the services themselves take it (dds::RunServiceMain):
///  - the first SIGINT, SIGTERM or SIGHUP is a stop request: the commands' wait loops poll StopRequested() and
///    stop the stack the orderly way (LocalStack::Stop: the gateway lands on its SIGTERM, then the others),
///    instead of dying and leaving the services flying;
///  - a second SIGINT or SIGTERM, or SIGUSR1, is an emergency stop: SIGUSR1 to the gateway (its motors stop; see
///    SetEmergencyStopTarget). SIGHUP never is one.
/// The services run in process groups of their own (util::ProcessSupervisor), so a terminal's Ctrl-C reaches the
/// command alone and is counted once. WatchStopSignals() is called by the command (`fly` and `experiment` in
/// their CLI callbacks, `up` once its arguments are checked) before it creates any thread (the signals are blocked in the calling thread and so in every thread created
/// after it); callers that never call it (the commands' in-process tests) never see a stop request. Idempotent.
void WatchStopSignals();

/// Whether a stop request arrived since WatchStopSignals().
bool StopRequested();
/// The signal of the first stop request, or 0.
int StopSignal();

/// The gateway an emergency stop is forwarded to (LocalStack sets it while its gateway runs, through a pidfd, so
/// that a reaped gateway's pid given to another process is never signalled); 0: none.
void SetEmergencyStopTarget(pid_t gateway);

/// If the first stop request was SIGINT: dies by it (default disposition, unblocked, raised), after the orderly
/// stop and the command's output, so that a calling shell script sees a Ctrl-C and stops too (a command that
/// handles SIGINT and exits normally would let the script go on with its next step). Else returns.
void ExitByTheStopSignal();

}  // namespace skyshield::cli
