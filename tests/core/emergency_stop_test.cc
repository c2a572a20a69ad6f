// The emergency stop runs once per death: a failed NBV_DEMAND and std::terminate end in
// abort(), whose SIGABRT reaches the fatal signal handler, and each of them used to run the
// stops (the robot got its stop packets twice). Each death here happens in a forked child
// (death test, "fast" style: no re-exec, so the pipe made here is the child's too) whose
// registered action writes one byte per call to the pipe; the parent counts them.
#include <fcntl.h>
#include <unistd.h>

#include <csignal>
#include <exception>
#include <string>

#include <gtest/gtest.h>

#include "nbv/core/check.h"
#include "nbv/core/emergency_stop.h"

namespace nbv {
namespace {

struct Pipe {
  Pipe() {
    if (::pipe2(fds, O_NONBLOCK | O_CLOEXEC) != 0) ADD_FAILURE() << "pipe2 failed";
  }
  ~Pipe() {
    ::close(fds[0]);
    ::close(fds[1]);
  }
  /// Every byte written so far (the child is dead: nothing more comes).
  std::string Drain() const {
    std::string bytes;
    char buffer[64];
    ssize_t n = 0;
    while ((n = ::read(fds[0], buffer, sizeof(buffer))) > 0) bytes.append(buffer, n);
    return bytes;
  }
  int fds[2] = {-1, -1};
};

// An action as a robot base registers one: async-signal-safe, write(2) only.
struct Marker {
  int fd;
  char byte;
};
void WriteMarker(void* context) noexcept {
  const auto* m = static_cast<const Marker*>(context);
  [[maybe_unused]] const ssize_t n = ::write(m->fd, &m->byte, 1);
}

class EmergencyStopDeath : public ::testing::Test {
 protected:
  void SetUp() override { GTEST_FLAG_SET(death_test_style, "fast"); }
  // In the child: the handlers a live Er1Driver installs, and one registered action.
  void Arm() {
    InstallFatalStopHandlers();
    RegisterEmergencyStop(&WriteMarker, &marker_);
  }
  Pipe pipe_;
  Marker marker_{pipe_.fds[1], 'a'};
};

TEST_F(EmergencyStopDeath, FailedDemandSendsTheStopOnce) {
  EXPECT_EXIT(
      {
        Arm();
        NBV_DEMAND(pipe_.fds[0] < 0, "forced");
      },
      ::testing::KilledBySignal(SIGABRT), "invariant failed");
  EXPECT_EQ(pipe_.Drain(), "a");
}

TEST_F(EmergencyStopDeath, TerminateSendsTheStopOnce) {
  EXPECT_EXIT(
      {
        Arm();
        std::terminate();
      },
      ::testing::KilledBySignal(SIGABRT), "std::terminate: robot emergency stop sent");
  EXPECT_EQ(pipe_.Drain(), "a");
}

TEST_F(EmergencyStopDeath, FatalSignalSendsTheStopOnce) {
  EXPECT_EXIT(
      {
        Arm();
        std::raise(SIGQUIT);
      },
      ::testing::KilledBySignal(SIGQUIT), "signal 03: robot emergency stop sent");
  EXPECT_EQ(pipe_.Drain(), "a");
}

// Every live registration is run, once each; an explicit RunEmergencyStops (a caller about
// to end the process another way) is not a death and does not count as one.
TEST_F(EmergencyStopDeath, EveryRegisteredStopRunsOnceAtDeath) {
  Marker second{pipe_.fds[1], 'b'};
  EXPECT_EXIT(
      {
        Arm();
        RegisterEmergencyStop(&WriteMarker, &second);
        RunEmergencyStops();
        std::terminate();
      },
      ::testing::KilledBySignal(SIGABRT), "emergency stop sent");
  EXPECT_EQ(pipe_.Drain(), "abab");
}

// In a living process RunEmergencyStops runs the actions every time it is called, and an
// unregistered action no more.
TEST(EmergencyStop, RunsEveryCallWhileRegistered) {
  Pipe pipe;
  Marker marker{pipe.fds[1], 'x'};
  {
    const EmergencyStopRegistration registration(&WriteMarker, &marker);
    RunEmergencyStops();
    RunEmergencyStops();
  }
  RunEmergencyStops();
  EXPECT_EQ(pipe.Drain(), "xx");
}

}  // namespace
}  // namespace nbv
