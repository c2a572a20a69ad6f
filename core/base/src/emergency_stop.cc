#include "nbv/core/emergency_stop.h"

#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdlib>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <thread>

namespace nbv {
namespace {

// Lock-free slots: a signal handler may read them while another thread (un)registers.
struct Slot {
  std::atomic<bool> claimed{false};
  std::atomic<EmergencyStopAction> action{nullptr};
  std::atomic<void*> context{nullptr};
  std::atomic<int> running{0};  // RunEmergencyStops calls inside this slot
};
static_assert(std::atomic<EmergencyStopAction>::is_always_lock_free);
static_assert(std::atomic<void*>::is_always_lock_free);
static_assert(std::atomic<int>::is_always_lock_free);

Slot g_slots[kMaxEmergencyStops];
// RunEmergencyStopsBeforeDeath: 0 not yet, 1 running, 2 done.
std::atomic<int> g_death_stops{0};
std::terminate_handler g_previous_terminate = nullptr;

void WriteStderr(const char* text) noexcept {
  std::size_t n = 0;
  while (text[n] != '\0') ++n;
  [[maybe_unused]] const ssize_t written = ::write(STDERR_FILENO, text, n);
}

extern "C" void OnFatalSignal(int signal) {
  RunEmergencyStopsBeforeDeath();
  // The signal number without snprintf (not async-signal-safe).
  char text[] = "\nnbv: signal 00: robot emergency stop sent, dying of the signal\n";
  text[13] = static_cast<char>('0' + signal / 10 % 10);
  text[14] = static_cast<char>('0' + signal % 10);
  WriteStderr(text);
  std::signal(signal, SIG_DFL);
  std::raise(signal);  // delivered when this handler returns: the default action
}

[[noreturn]] void OnTerminate() {
  RunEmergencyStopsBeforeDeath();
  WriteStderr("nbv: std::terminate: robot emergency stop sent\n");
  if (g_previous_terminate != nullptr) g_previous_terminate();
  std::abort();
}

}  // namespace

int RegisterEmergencyStop(EmergencyStopAction action, void* context) {
  for (int i = 0; i < kMaxEmergencyStops; ++i) {
    Slot& s = g_slots[i];
    bool expected = false;
    if (!s.claimed.compare_exchange_strong(expected, true)) continue;
    s.context.store(context);
    s.action.store(action);
    return i;
  }
  throw std::length_error("emergency stop: more than " + std::to_string(kMaxEmergencyStops) +
                          " robot bases registered at once");
}

void UnregisterEmergencyStop(int handle) noexcept {
  if (handle < 0 || handle >= kMaxEmergencyStops) return;
  Slot& s = g_slots[handle];
  s.action.store(nullptr);
  // A RunEmergencyStops that loaded the action before the store may still be inside it.
  while (s.running.load() != 0) std::this_thread::yield();
  s.context.store(nullptr);
  s.claimed.store(false);
}

void RunEmergencyStops() noexcept {
  for (Slot& s : g_slots) {
    s.running.fetch_add(1);
    const EmergencyStopAction action = s.action.load();
    if (action != nullptr) action(s.context.load());
    s.running.fetch_sub(1);
  }
}

void RunEmergencyStopsBeforeDeath() noexcept {
  int expected = 0;
  if (!g_death_stops.compare_exchange_strong(expected, 1) && expected == 2) return;
  RunEmergencyStops();
  g_death_stops.store(2);
}

void InstallFatalStopHandlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    g_previous_terminate = std::set_terminate(&OnTerminate);
    for (int signal : {SIGABRT, SIGHUP, SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGQUIT, SIGTERM,
                       SIGINT}) {
      struct sigaction current {};
      if (::sigaction(signal, nullptr, &current) != 0) continue;
      const bool default_action =
          (current.sa_flags & SA_SIGINFO) == 0 && current.sa_handler == SIG_DFL;
      if (!default_action) continue;  // handled or ignored by the program: its choice
      struct sigaction action {};
      action.sa_handler = OnFatalSignal;
      sigemptyset(&action.sa_mask);
      action.sa_flags = SA_ONSTACK;
      ::sigaction(signal, &action, nullptr);
    }
  });
}

}  // namespace nbv
