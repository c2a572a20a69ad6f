// Er1Base (MobileBase on the ER-1) and its safety watchdog, against the pty emulator.
#include "nbv/hw/er1_base.h"

#include <csignal>
#include <cmath>
#include <functional>
#include <iostream>
#include <thread>

#include <gtest/gtest.h>

#include "nbv/core/action_space.h"
#include "nbv/hw/er1_emulator.h"
#include "wait_for.h"

namespace nbv::hw {
namespace {

using test::WaitFor;

using std::chrono::steady_clock;
constexpr double kStopDeadlineS = 0.1;  // the bound

Er1BaseOptions TestOptions(const Er1Emulator& emulator) {
  Er1BaseOptions o;
  o.er1.serial.path = emulator.port_path();
  o.er1.reply_timeout_s = 0.6;  // generous: test machines are loaded
  o.follower.ring_radius_m = 1.0;
  o.handle_stop_signals = false;
  return o;
}

double Seconds(steady_clock::duration d) { return std::chrono::duration<double>(d).count(); }

// A long counter-clockwise action: keeps the motors running while a fault is injected.
RingAction LongAction() { return MakeRingAction(0.0, 1.5, 0.1, 1.0); }

TEST(Er1BaseOptions, ValidateNamesTheBadField) {
  Er1BaseOptions o;
  EXPECT_NO_THROW(o.Validate());
  o.follower.axle_length_m = 0.4;
  try {
    o.Validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("axle_length_m"), std::string::npos) << e.what();
  }
  o = Er1BaseOptions{};
  o.control_period_s = 0;
  EXPECT_THROW(o.Validate(), std::invalid_argument);
}

TEST(Er1Base, RingPoseFacesTheCounterClockwiseTangent) {
  const Eigen::Isometry3d X_WB = RingBasePose(M_PI / 2, 2.0);
  EXPECT_NEAR(X_WB.translation().x(), 0.0, 1e-12);
  EXPECT_NEAR(X_WB.translation().y(), 2.0, 1e-12);
  // x_B points along -x_W at the top of the ring (counter-clockwise).
  EXPECT_NEAR((X_WB.linear() * Eigen::Vector3d::UnitX()).x(), -1.0, 1e-12);
}

TEST(Er1Base, ExecutesARingActionToItsTargetWithEncoderOdometry) {
  Er1EmulatorOptions emulated;
  emulated.initial_X_WB = RingBasePose(0.0, 1.0);
  Er1Emulator emulator(emulated);
  const Er1BaseOptions options = TestOptions(emulator);
  Er1Base base(options);
  EXPECT_TRUE(base.IsIdle());
  const double target = 0.12;
  base.Execute(MakeRingAction(0.0, target, 0.25, 1.0));
  EXPECT_FALSE(base.IsIdle());
  ASSERT_TRUE(WaitFor([&] { return base.IsIdle(); }, 10.0)) << "action never finished";
  EXPECT_FALSE(base.fault().has_value());
  EXPECT_TRUE(emulator.motors_stopped());

  const Odometry odom = base.GetOdometry();
  EXPECT_NEAR(odom.ring_angle_rad, target, 0.02);
  // Odometry (Player's mid-point integration of 50 ms encoder polls) against the emulated
  // robot's exactly integrated pose.
  const Eigen::Isometry3d truth = emulator.true_X_WB();
  EXPECT_LT((odom.X_WB.translation() - truth.translation()).norm(), 0.002);
  EXPECT_LT(Eigen::AngleAxisd(odom.X_WB.linear().transpose() * truth.linear()).angle(), 0.002);
  EXPECT_NEAR(RingFollower::RingAngle(truth, target), target, 0.02);
  EXPECT_NEAR(odom.X_WB.translation().head<2>().norm(), 1.0, 0.02);  // stayed on the ring
  // Wheel travel equals the emulator's true integrated ticks (left axis inverted).
  const double m = options.er1.metres_per_tick;
  EXPECT_NEAR(odom.left_wheel_m, -emulator.axis(0).odometer_ticks * m, 20 * m);
  EXPECT_NEAR(odom.right_wheel_m, emulator.axis(1).odometer_ticks * m, 20 * m);
  // Turning left along the ring: the outer (right) wheel travels (R + a/2)/(R - a/2) as far.
  EXPECT_GT(odom.right_wheel_m, odom.left_wheel_m);
  EXPECT_NEAR(odom.right_wheel_m / odom.left_wheel_m, (1.0 + 0.19) / (1.0 - 0.19), 0.15);
}

// Odometry over a slow link (5 ms replies) with the controller's thread starved for 80 ms
// every 0.3 s, each a late reply of the adaptive timeout (motors stopped, then restarted):
// after three 0.4 m drives at 0.4 m/s, within a fraction of a millimetre of the truth.
// Reading the wheels one exchange apart it was 8 mm off; restarting one wheel before the
// other after a late reply, or a round trip before the other, left it millimetres off too.
TEST(Er1Base, OdometryStaysWithTheTruthOverASlowLinkWithLateReplies) {
  Er1EmulatorOptions emulated;
  emulated.initial_X_WB = RingBasePose(0.0, 1.0);
  emulated.reply_delay_s = 0.005;
  Er1Emulator emulator(emulated);
  Er1Base base(TestOptions(emulator));
  double angle = 0.0;
  for (int drive = 0; drive < 3; ++drive) {
    base.Execute(MakeRingAction(angle, angle + 0.4, 0.4, 1.0));
    angle += 0.4;
    auto stalled = steady_clock::now();
    while (!base.IsIdle()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
      if (steady_clock::now() - stalled > std::chrono::milliseconds(300)) {
        emulator.Stall(0.08);
        stalled = steady_clock::now();
      }
    }
    ASSERT_FALSE(base.fault().has_value()) << base.fault()->message;
  }
  const Eigen::Isometry3d truth = emulator.true_X_WB();
  const Odometry odom = base.GetOdometry();
  const double error_m = (odom.X_WB.translation() - truth.translation()).norm();
  std::cout << "[ odometry ] after 1.2 m with late replies: " << error_m * 1e3 << " mm off\n";
  EXPECT_LT(error_m, 0.001);
  EXPECT_LT(Eigen::AngleAxisd(odom.X_WB.linear().transpose() * truth.linear()).angle(), 0.001);
  EXPECT_NEAR(odom.ring_angle_rad, 1.2, 0.02);
}

TEST(Er1Base, StayActionAndStopLeaveTheMotorsStopped) {
  Er1Emulator emulator;
  Er1Base base(TestOptions(emulator));
  base.Execute(MakeRingAction(0.0, 0.0, 0.2, 1.0));
  ASSERT_TRUE(WaitFor([&] { return base.IsIdle(); }, 1.0));
  EXPECT_NEAR(base.GetOdometry().ring_angle_rad, 0.0, 1e-9);

  base.Execute(LongAction());
  ASSERT_TRUE(WaitFor([&] { return !emulator.motors_stopped(); }, 1.0));
  base.Stop();
  EXPECT_TRUE(base.IsIdle());
  EXPECT_TRUE(emulator.motors_stopped());
  EXPECT_FALSE(base.fault().has_value());
  base.Execute(LongAction());  // a stop is not a fault: the base drives again
  EXPECT_TRUE(WaitFor([&] { return !emulator.motors_stopped(); }, 1.0));
}

struct WatchdogCase {
  const char* name;
  std::function<void(Er1Emulator&)> inject;
  double device_away_s;  // how long the device cannot hear the stop (stall / unplugged)
};

class Er1Watchdog : public ::testing::TestWithParam<WatchdogCase> {};

TEST_P(Er1Watchdog, FaultIsReportedAndMotorsStopInTime) {
  Er1Emulator emulator;
  Er1Base base(TestOptions(emulator));
  base.Execute(LongAction());
  ASSERT_TRUE(WaitFor([&] { return !emulator.motors_stopped(); }, 1.0));
  const auto injected = steady_clock::now();
  GetParam().inject(emulator);
  ASSERT_TRUE(WaitFor([&] { return base.fault().has_value(); }, 3.0)) << "fault not detected";
  const Er1FaultRecord fault = *base.fault();
  EXPECT_NE(fault.message.find(emulator.port_path()), std::string::npos) << fault.message;
  EXPECT_TRUE(base.IsIdle());
  EXPECT_THROW(base.Execute(LongAction()), std::runtime_error);

  ASSERT_TRUE(WaitFor([&] { return emulator.motors_stopped(); }, 3.0)) << "motors still running";
  const auto stopped = *emulator.stopped_at();
  // The fault happens when the emulator first applies it to a byte on the wire (the next
  // exchange after the request: up to a control period later).
  ASSERT_TRUE(emulator.fault_applied_at().has_value());
  const auto happened = *emulator.fault_applied_at();
  const double detect_s = Seconds(fault.detected - injected);
  const double latency_s = Seconds(stopped - fault.detected);
  const double fault_to_stopped_s = Seconds(stopped - happened);
  std::cout << "[ latency ] " << GetParam().name << ": detected after " << detect_s * 1e3
            << " ms, motors stopped " << latency_s * 1e3 << " ms after detection, "
            << fault_to_stopped_s * 1e3 << " ms after the fault hit the wire ("
            << fault.message << ")\n";
  RecordProperty("stop_latency_ms", std::to_string(latency_s * 1e3));
  RecordProperty("fault_to_stopped_ms", std::to_string(fault_to_stopped_s * 1e3));
  if (GetParam().device_away_s == 0.0) {
    EXPECT_LT(latency_s, kStopDeadlineS);
    // The link still carries a stop: the adaptive reply timeout (max(30 ms, 4 x p99 round
    // trip)) notices the fault, so the motors stop within the bound of the fault itself.
    EXPECT_LT(fault_to_stopped_s, kStopDeadlineS);
  } else {
    // The device could not hear anything meanwhile: stopped within the deadline of its return.
    EXPECT_LT(Seconds(stopped - injected), GetParam().device_away_s + kStopDeadlineS + 0.1);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Faults, Er1Watchdog,
    ::testing::Values(
        WatchdogCase{"CorruptChecksum", [](Er1Emulator& e) { e.CorruptReplies(1); }, 0.0},
        WatchdogCase{"DroppedBytes", [](Er1Emulator& e) { e.DropReplyBytes(1); }, 0.0},
        WatchdogCase{"DroppedCommandBytes", [](Er1Emulator& e) { e.DropCommandBytes(1); }, 0.0},
        WatchdogCase{"Stall", [](Er1Emulator& e) { e.Stall(1.2); }, 1.2},
        WatchdogCase{"DisconnectAndReplug", [](Er1Emulator& e) { e.Disconnect(0.5); }, 0.5}),
    [](const ::testing::TestParamInfo<WatchdogCase>& p) { return p.param.name; });

TEST(Er1Watchdog, SigintStopsTheMotorsWithinTheDeadline) {
  Er1Emulator emulator;
  Er1BaseOptions options = TestOptions(emulator);
  options.handle_stop_signals = true;
  options.reraise_stop_signal = false;  // the test process must survive
  Er1Base base(options);
  base.Execute(LongAction());
  ASSERT_TRUE(WaitFor([&] { return !emulator.motors_stopped(); }, 1.0));
  const auto raised = steady_clock::now();
  std::raise(SIGINT);
  ASSERT_TRUE(WaitFor([&] { return emulator.motors_stopped(); }, 1.0));
  const double latency_s = Seconds(*emulator.stopped_at() - raised);
  std::cout << "[ latency ] SIGINT: motors stopped " << latency_s * 1e3 << " ms after raise()\n";
  RecordProperty("stop_latency_ms", std::to_string(latency_s * 1e3));
  EXPECT_LT(latency_s, kStopDeadlineS);
  // The watchdog stops first and records the fault right after.
  ASSERT_TRUE(WaitFor([&] { return base.fault().has_value(); }, 1.0));
  EXPECT_NE(base.fault()->message.find("SIGINT"), std::string::npos);
  EXPECT_THROW(base.Execute(LongAction()), std::runtime_error);
}

TEST(Er1Watchdog, ExceptionInTheCallerStopsTheMotorsOnUnwind) {
  Er1Emulator emulator;
  steady_clock::time_point thrown;
  try {
    Er1Base base(TestOptions(emulator));
    base.Execute(LongAction());
    ASSERT_TRUE(WaitFor([&] { return !emulator.motors_stopped(); }, 1.0));
    thrown = steady_clock::now();
    throw std::runtime_error("planner failed");
  } catch (const std::runtime_error&) {
  }
  ASSERT_TRUE(emulator.motors_stopped());
  const double latency_s = Seconds(*emulator.stopped_at() - thrown);
  std::cout << "[ latency ] exception: motors stopped " << latency_s * 1e3 << " ms after throw\n";
  EXPECT_LT(latency_s, kStopDeadlineS);
}

// A clock that can be made to fail: an exception inside the control loop.
class FailingClock final : public Clock {
 public:
  std::atomic<bool> fail{false};

 private:
  double DoNow() const override {
    if (fail) throw std::runtime_error("test clock failed");
    return 0.0;
  }
};

TEST(Er1Watchdog, ExceptionInTheControlLoopStopsTheMotors) {
  Er1Emulator emulator;
  FailingClock clock;
  Er1Base base(TestOptions(emulator), &clock);
  base.Execute(LongAction());
  ASSERT_TRUE(WaitFor([&] { return !emulator.motors_stopped(); }, 1.0));
  clock.fail = true;
  ASSERT_TRUE(WaitFor([&] { return base.fault().has_value(); }, 1.0));
  ASSERT_TRUE(WaitFor([&] { return emulator.motors_stopped(); }, 1.0));
  const double latency_s = Seconds(*emulator.stopped_at() - base.fault()->detected);
  std::cout << "[ latency ] control-loop exception: motors stopped " << latency_s * 1e3
            << " ms after detection\n";
  EXPECT_LT(latency_s, kStopDeadlineS);
  EXPECT_EQ(base.fault()->message, "test clock failed");
}

TEST(Er1Watchdog, ReportedFaultStopsTheMotorsAndIsSticky) {
  Er1Emulator emulator;
  Er1Base base(TestOptions(emulator));
  base.Execute(LongAction());
  ASSERT_TRUE(WaitFor([&] { return !emulator.motors_stopped(); }, 1.0));
  const auto reported = steady_clock::now();
  base.ReportFault("agent: exception in perception");
  EXPECT_TRUE(emulator.motors_stopped());
  EXPECT_LT(Seconds(*emulator.stopped_at() - reported), kStopDeadlineS);
  EXPECT_TRUE(base.IsIdle());
  EXPECT_EQ(base.fault()->message, "agent: exception in perception");
  EXPECT_THROW(base.Execute(LongAction()), std::runtime_error);
}

}  // namespace
}  // namespace nbv::hw
