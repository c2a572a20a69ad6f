#pragma once

namespace nbv {

/// The process-wide emergency stop: actions that must run before the process dies, however
/// it dies (a failed NBV_DEMAND, std::terminate, a fatal signal, a second SIGINT/SIGTERM).
/// A live robot base registers one (e.g. the ER-1 driver's pre-encoded stop packets written
/// to its serial fd with write(2)). An action runs inside signal handlers, possibly on any
/// thread and while another thread holds any lock: it may only call async-signal-safe
/// functions (write(2), lock-free atomics) and must not allocate or throw.
using EmergencyStopAction = void (*)(void* context) noexcept;

/// Most actions registered at once (one per live robot base; more is a programming error).
inline constexpr int kMaxEmergencyStops = 8;

/// Registers `action(context)` until the returned handle is passed to
/// UnregisterEmergencyStop. Throws std::length_error when kMaxEmergencyStops are live.
int RegisterEmergencyStop(EmergencyStopAction action, void* context);
/// Removes a registration; when it returns, the action is not running and will not run
/// again (it waits for a concurrent RunEmergencyStops to leave it). -1 is ignored.
void UnregisterEmergencyStop(int handle) noexcept;

/// Runs every registered action now. Async-signal-safe and reentrant; a caller about to
/// end the process some other way may call it.
void RunEmergencyStops() noexcept;

/// The process-death paths' call (NBV_DEMAND, std::terminate, the fatal signal handler,
/// the CLI's second SIGINT): RunEmergencyStops, unless a death path already ran them to
/// the end, so that one death sends the stop once (NBV_DEMAND's and the terminate
/// handler's abort() raises SIGABRT, whose handler would send it again). A death path that
/// finds another still running them (two threads dying at once, or a signal inside an
/// action) runs them too rather than die before they are sent. Async-signal-safe.
void RunEmergencyStopsBeforeDeath() noexcept;

/// Installs, once per process (later calls do nothing), the handlers that run the
/// emergency stops before the process dies: std::set_terminate (then the previous
/// terminate handler: the default prints the exception and aborts), and for SIGABRT,
/// SIGHUP, SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGQUIT, SIGTERM and SIGINT a handler that runs
/// the stops and then dies of the signal (the default action, so exit status and core
/// dump are unchanged) — only where the disposition is still the default: a program that
/// handles a signal itself (the CLI's StopSignal for SIGINT/SIGTERM: a graceful stop) or
/// ignores it (nohup) keeps its choice. NBV_DEMAND runs the stops itself before aborting.
void InstallFatalStopHandlers();

/// RAII registration (not copyable or movable: the context usually points at its owner).
class EmergencyStopRegistration {
 public:
  EmergencyStopRegistration(EmergencyStopAction action, void* context)
      : handle_(RegisterEmergencyStop(action, context)) {}
  ~EmergencyStopRegistration() { UnregisterEmergencyStop(handle_); }
  EmergencyStopRegistration(const EmergencyStopRegistration&) = delete;
  EmergencyStopRegistration& operator=(const EmergencyStopRegistration&) = delete;

 private:
  int handle_;
};

}  // namespace nbv
