// Every way of dying stops the motors: a child process (er1_die_helper) drives a real
// Er1Base against the emulated ER-1 on its pty, then dies of a failed NBV_DEMAND,
// std::terminate, SIGHUP, SIGABRT, SIGQUIT, SIGTERM (the graceful path, exit 143), a second
// SIGINT or SIGKILL (the StopGuardian child); the emulator must see both axes latch velocity
// zero within 100 ms of the trigger (steady_clock on both sides of the pty: CLOCK_MONOTONIC
// is system-wide).
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <functional>
#include <iostream>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "nbv/hw/er1_driver.h"
#include "nbv/hw/er1_emulator.h"
#include "wait_for.h"

extern char** environ;

namespace nbv::hw {
namespace {

using test::WaitFor;

using std::chrono::steady_clock;
constexpr double kStopDeadlineS = 0.1;  // the bound

// The helper as a child process with a pipe to its stdin.
class Child {
 public:
  Child(const std::string& port, const std::string& mode, bool guardian = false) {
    int fds[2];
    if (::pipe2(fds, O_CLOEXEC) != 0) throw std::runtime_error("pipe failed");
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, fds[0], STDIN_FILENO);
    std::string exe = NBV_ER1_DIE_HELPER;
    std::string guardian_arg = "guardian";
    char* argv[] = {exe.data(), const_cast<char*>(port.c_str()), const_cast<char*>(mode.c_str()),
                    guardian ? guardian_arg.data() : nullptr, nullptr};
    const int rc = posix_spawn(&pid_, exe.c_str(), &actions, nullptr, argv, environ);
    posix_spawn_file_actions_destroy(&actions);
    ::close(fds[0]);
    stdin_ = fds[1];
    if (rc != 0) throw std::runtime_error("cannot start " + exe);
  }
  ~Child() {
    if (pid_ > 0) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
    ::close(stdin_);
  }
  void Poke() const { [[maybe_unused]] const ssize_t n = ::write(stdin_, "g", 1); }
  void Signal(int signal) const { ::kill(pid_, signal); }
  /// The wait status once the child ended within `timeout_s`, -1 if it did not.
  int Wait(double timeout_s) {
    int status = 0;
    const bool ended = WaitFor([&] { return ::waitpid(pid_, &status, WNOHANG) == pid_; }, timeout_s);
    if (!ended) return -1;
    pid_ = -1;
    return status;
  }

 private:
  pid_t pid_ = -1;
  int stdin_ = -1;
};

struct DeathCase {
  const char* name;
  const char* mode;
  bool guardian;                                     // run the StopGuardian child
  std::function<void(Child&, Er1Emulator&)> before;  // while driving, before the trigger
  std::function<void(Child&)> trigger;
  std::function<void(int status)> check_status;
};

void PrintTo(const DeathCase& c, std::ostream* os) { *os << c.name; }

void DiedOf(int signal, int status) {
  ASSERT_TRUE(WIFSIGNALED(status)) << "status " << status;
  EXPECT_EQ(WTERMSIG(status), signal);
}

void Nothing(Child&, Er1Emulator&) {}

class Er1FatalStop : public ::testing::TestWithParam<DeathCase> {};

TEST_P(Er1FatalStop, EmulatorSeesTheStopWithin100Ms) {
  Er1Emulator emulator;
  Child child(emulator.port_path(), GetParam().mode, GetParam().guardian);
  ASSERT_TRUE(WaitFor([&] { return !emulator.motors_stopped(); }, 10.0))
      << "the helper never started the motors";
  std::this_thread::sleep_for(std::chrono::milliseconds(150));  // a few control steps
  GetParam().before(child, emulator);
  ASSERT_FALSE(emulator.motors_stopped());
  const auto triggered = steady_clock::now();
  GetParam().trigger(child);
  ASSERT_TRUE(WaitFor([&] { return emulator.motors_stopped(); }, 3.0))
      << GetParam().name << ": the motors were not stopped";
  const double latency_s = std::chrono::duration<double>(*emulator.stopped_at() - triggered).count();
  std::cout << "[ latency ] " << GetParam().name << ": motors stopped " << latency_s * 1e3
            << " ms after the trigger\n";
  RecordProperty("stop_latency_ms", std::to_string(latency_s * 1e3));
  EXPECT_LT(latency_s, kStopDeadlineS);
  const int status = child.Wait(10.0);
  ASSERT_NE(status, -1) << "the helper did not end";
  GetParam().check_status(status);
  // The stop that reached the emulator is the whole sequence (both axes at velocity 0).
  EXPECT_EQ(emulator.axis(0).active_velocity, 0);
  EXPECT_EQ(emulator.axis(1).active_velocity, 0);
}

// Without "guardian" the in-process handlers alone must stop the motors.
INSTANTIATE_TEST_SUITE_P(
    WaysOfDying, Er1FatalStop,
    ::testing::Values(
        DeathCase{"NbvDemand", "demand", false, Nothing, [](Child& c) { c.Poke(); },
                  [](int s) { DiedOf(SIGABRT, s); }},
        DeathCase{"StdTerminate", "terminate", false, Nothing, [](Child& c) { c.Poke(); },
                  [](int s) { DiedOf(SIGABRT, s); }},
        DeathCase{"Sighup", "signal", false, Nothing, [](Child& c) { c.Signal(SIGHUP); },
                  [](int s) { DiedOf(SIGHUP, s); }},
        DeathCase{"Sigabrt", "signal", false, Nothing, [](Child& c) { c.Signal(SIGABRT); },
                  [](int s) { DiedOf(SIGABRT, s); }},
        DeathCase{"Sigquit", "signal", false, Nothing, [](Child& c) { c.Signal(SIGQUIT); },
                  [](int s) { DiedOf(SIGQUIT, s); }},
        // Graceful: the base stops at once, the program ends 0.5 s later with 128 + 15.
        DeathCase{"SigtermGraceful", "sigterm", false, Nothing,
                  [](Child& c) { c.Signal(SIGTERM); },
                  [](int s) {
                    ASSERT_TRUE(WIFEXITED(s)) << "status " << s;
                    EXPECT_EQ(WEXITSTATUS(s), 143);
                  }},
        // The base leaves signals to StopSignal, whose first SIGINT only sets the flag
        // (nobody acts on it: a long retraining) and must not stop the motors; the second
        // must, and the process dies of SIGINT.
        DeathCase{"SecondSigint", "second-sigint", false,
                  [](Child& c, Er1Emulator& e) {
                    c.Signal(SIGINT);
                    std::this_thread::sleep_for(std::chrono::milliseconds(300));
                    EXPECT_FALSE(e.motors_stopped()) << "the first SIGINT stopped the motors";
                  },
                  [](Child& c) { c.Signal(SIGINT); }, [](int s) { DiedOf(SIGINT, s); }},
        // SIGKILL cannot be caught and the RCM has no command timeout: only the
        // StopGuardian child (Er1Options::stop_guardian, on by default) can stop the motors.
        DeathCase{"SigkillGuardian", "signal", true, Nothing, [](Child& c) { c.Signal(SIGKILL); },
                  [](int s) { DiedOf(SIGKILL, s); }}),
    [](const ::testing::TestParamInfo<DeathCase>& p) { return p.param.name; });

// Without the guardian nothing stops a killed process's motors (why it exists; and the
// emulator, like the RCM, has no command timeout that would hide a missing stop above).
TEST(Er1FatalStop, SigkillWithoutTheGuardianLeavesTheMotorsRunning) {
  Er1Emulator emulator;
  Child child(emulator.port_path(), "signal");
  ASSERT_TRUE(WaitFor([&] { return !emulator.motors_stopped(); }, 10.0));
  child.Signal(SIGKILL);
  ASSERT_NE(child.Wait(10.0), -1);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_FALSE(emulator.motors_stopped());
}

// The action the handlers run is exactly SETVEL 0 + UPDATE per axis, all checksums valid.
TEST(Er1FatalStop, EmergencyBytesAreTheStopPackets) {
  const auto bytes = Er1Driver::EmergencyStopBytes();
  std::size_t at = 0;
  for (std::uint8_t axis : {kEr1LeftAxis, kEr1RightAxis}) {
    for (Er1Opcode op : {Er1Opcode::kSetVel, Er1Opcode::kUpdate}) {
      const std::size_t n = 4 + static_cast<std::size_t>(Er1ArgumentBytes(op));
      const Er1Command c = DecodeEr1Command(std::span(bytes).subspan(at, n));
      EXPECT_EQ(c, (Er1Command{axis, op, 0}));
      at += n;
    }
  }
  EXPECT_EQ(at, bytes.size());
}

}  // namespace
}  // namespace nbv::hw
