// The ER-1 driver against the emulated Robot Control Module on a pseudo-terminal.
#include "nbv/hw/er1_driver.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "nbv/hw/er1_emulator.h"
#include "wait_for.h"

namespace nbv::hw {
namespace {

using test::WaitFor;

using std::chrono::steady_clock;

Er1Options TestOptions(const Er1Emulator& emulator) {
  Er1Options o;
  o.serial.path = emulator.port_path();
  o.reply_timeout_s = 0.6;  // generous: test machines are loaded
  return o;
}

std::vector<Er1Command> Commands(const Er1Emulator& emulator, std::size_t from = 0) {
  std::vector<Er1Command> out;
  const auto log = emulator.log();
  for (std::size_t i = from; i < log.size(); ++i) out.push_back(log[i].command);
  return out;
}

TEST(Er1Options, DefaultsArePlayersAndValidateNamesTheBadField) {
  const Er1Options o;
  EXPECT_NO_THROW(o.Validate());
  EXPECT_DOUBLE_EQ(o.metres_per_tick, 5.8351e-6);
  EXPECT_DOUBLE_EQ(o.axle_length_m, 0.38);
  EXPECT_DOUBLE_EQ(o.reply_timeout_s, 0.1);
  EXPECT_DOUBLE_EQ(o.reply_timeout_floor_s, 0.03);
  EXPECT_DOUBLE_EQ(o.reply_timeout_rtt_factor, 4.0);
  EXPECT_EQ(o.serial.baud, 230400);
  EXPECT_EQ(o.left_sign, -1);
  EXPECT_EQ(o.right_sign, 1);
  EXPECT_TRUE(o.serial.toggle_dtr);
  Er1Options bad = o;
  bad.left_sign = 0;
  try {
    bad.Validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("left_sign"), std::string::npos) << e.what();
  }
  bad = o;
  bad.serial.baud = 12345;
  try {
    bad.Validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("12345"), std::string::npos) << e.what();
  }
  bad = o;
  bad.metres_per_tick = -1;
  EXPECT_THROW(bad.Validate(), std::invalid_argument);
}

TEST(Er1Driver, MissingPortIsAClearError) {
  Er1Options o;
  o.serial.path = "/tmp/nbv_no_such_dir/ttyUSB9";
  try {
    Er1Driver driver(o);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/tmp/nbv_no_such_dir/ttyUSB9"), std::string::npos);
  }
}

TEST(Er1Driver, InitializeSendsPlayersSequenceAndToleratesDtrOnAPty) {
  Er1Emulator emulator;
  Er1Driver driver(TestOptions(emulator));
  EXPECT_EQ(driver.Initialize(), Er1EmulatorOptions{}.version_word);
  std::vector<Er1Command> expected = {{0, Er1Opcode::kGetVersion, 0},
                                      {1, Er1Opcode::kGetVersion, 0}};
  for (std::uint8_t axis : {0, 1}) {
    expected.push_back({axis, Er1Opcode::kReset, 0});
    expected.push_back({axis, Er1Opcode::kSetMotorCmd, 0});
    expected.push_back({axis, Er1Opcode::kSetLimitSwitchMode, 0});
    expected.push_back({axis, Er1Opcode::kSetProfileMode, 1});
    expected.push_back({axis, Er1Opcode::kSetVel, 0});
    expected.push_back({axis, Er1Opcode::kSetAccel, 0});
    expected.push_back({axis, Er1Opcode::kSetDecel, 0});
  }
  expected.push_back({0, Er1Opcode::kUpdate, 0});
  expected.push_back({1, Er1Opcode::kUpdate, 0});
  EXPECT_EQ(Commands(emulator), expected);
  EXPECT_EQ(emulator.rejected_packets(), 0);
  EXPECT_TRUE(emulator.motors_stopped());
  // Every write toggled DTR (TIOCMSET); on a pty the ioctl fails (ENOTTY), which Player
  // ignores and so do we: every one of the 18 writes failed to toggle and init still worked.
  EXPECT_EQ(driver.dtr_failures(), static_cast<int>(expected.size()));
}

TEST(Er1Driver, SetVelocityAndOdometryFollowPlayersSequences) {
  Er1Emulator emulator;
  const Er1Options options = TestOptions(emulator);
  Er1Driver driver(options);
  driver.Initialize();
  std::size_t from = emulator.log().size();
  driver.SetWheelSpeeds(0.1, 0.2);
  std::vector<Er1Command> expected;
  const std::int32_t units[2] = {driver.VelocityUnits(0.1, -1), driver.VelocityUnits(0.2, 1)};
  for (std::uint8_t axis : {0, 1}) {  // first command after a stop (Player's SetVelocity)
    expected.push_back({axis, Er1Opcode::kGetEventStatus, 0});
    expected.push_back({axis, Er1Opcode::kResetEventStatus, 0x0300});
    expected.push_back({axis, Er1Opcode::kSetMotorCmd, 0x6590});
    expected.push_back({axis, Er1Opcode::kSetProfileMode, 1});
    expected.push_back({axis, Er1Opcode::kSetVel, units[axis]});
    expected.push_back({axis, Er1Opcode::kSetAccel, 0x7E});
  }
  expected.push_back({0, Er1Opcode::kUpdate, 0});
  expected.push_back({1, Er1Opcode::kUpdate, 0});
  EXPECT_EQ(Commands(emulator, from), expected);
  EXPECT_EQ(units[0], -static_cast<std::int32_t>(0.1 / 5.8351e-6));

  from = emulator.log().size();
  driver.SetWheelSpeeds(0.15, 0.2);  // while moving: no motor re-initialisation
  const auto moving = Commands(emulator, from);
  ASSERT_EQ(moving.size(), 10u);
  EXPECT_EQ(moving[1], (Er1Command{0, Er1Opcode::kResetEventStatus, 0x0700}));
  EXPECT_EQ(moving[2].opcode, Er1Opcode::kSetVel);

  from = emulator.log().size();
  driver.ReadTicks();  // Player reads both axes twice and keeps the second reading
  EXPECT_EQ(Commands(emulator, from),
            (std::vector<Er1Command>{{0, Er1Opcode::kGetCmdPos, 0}, {1, Er1Opcode::kGetCmdPos, 0},
                                     {0, Er1Opcode::kGetCmdPos, 0}, {1, Er1Opcode::kGetCmdPos, 0}}));
  driver.Stop();
}

TEST(Er1Driver, DriveLatchesSignedVelocitiesAndOdometryMatchesTheEmulatorsTicks) {
  Er1Emulator emulator;
  const Er1Options options = TestOptions(emulator);
  Er1Driver driver(options);
  driver.Initialize();
  const std::size_t before = emulator.log().size();
  driver.SetWheelSpeeds(0.2, 0.3);
  // Velocities are latched only by UPDATE, the last two commands, one per axis.
  const auto sent = Commands(emulator, before);
  ASSERT_GE(sent.size(), 2u);
  EXPECT_EQ(sent[sent.size() - 2], (Er1Command{0, Er1Opcode::kUpdate, 0}));
  EXPECT_EQ(sent.back(), (Er1Command{1, Er1Opcode::kUpdate, 0}));
  const std::int32_t left_units = -static_cast<std::int32_t>(0.2 / options.metres_per_tick);
  const std::int32_t right_units = static_cast<std::int32_t>(0.3 / options.metres_per_tick);
  EXPECT_EQ(emulator.axis(0).active_velocity, left_units);  // left axis inverted
  EXPECT_EQ(emulator.axis(1).active_velocity, right_units);
  EXPECT_EQ(emulator.axis(0).motor_command, 0x6590);
  EXPECT_EQ(emulator.axis(0).acceleration, 0x7E);

  const auto t0 = steady_clock::now();
  std::this_thread::sleep_for(std::chrono::milliseconds(120));
  driver.SetWheelSpeeds(0.0, 0.0);  // zero velocity, no RESET: positions stay
  const double elapsed = std::chrono::duration<double>(steady_clock::now() - t0).count();
  ASSERT_TRUE(emulator.motors_stopped());

  const Er1Ticks ticks = driver.ReadTicks();
  EXPECT_EQ(ticks.left, -emulator.position(0));
  EXPECT_EQ(ticks.right, emulator.position(1));
  // Distance travelled is speed x time (loose: the exact time between UPDATEs is unknown).
  EXPECT_NEAR(ticks.left * options.metres_per_tick, 0.2 * elapsed, 0.2 * 0.03);
  EXPECT_NEAR(ticks.right * options.metres_per_tick, 0.3 * elapsed, 0.3 * 0.03);
  EXPECT_GT(ticks.right, ticks.left);

  driver.Stop();
  EXPECT_TRUE(emulator.motors_stopped());
  EXPECT_EQ(emulator.axis(0).resets, 2);  // init + stop
  const auto tail = Commands(emulator, emulator.log().size() - 8);
  EXPECT_EQ(tail[1], (Er1Command{0, Er1Opcode::kSetVel, 0}));
  EXPECT_EQ(tail[2], (Er1Command{0, Er1Opcode::kUpdate, 0}));
  EXPECT_EQ(tail[3], (Er1Command{0, Er1Opcode::kReset, 0}));
  EXPECT_EQ(tail[7], (Er1Command{1, Er1Opcode::kReset, 0}));
}

// Odometry pairs the two wheels' positions and the follower changes both speeds at once:
// each pair must be of one instant, not a round trip apart (a 20 ms link here). Read one
// exchange apart, a wheel at 0.4 m/s moved 8 mm in between, and the ring-training views
// were registered 2-6 mm off under load.
TEST(Er1Driver, BothAxesAreReadAndUpdatedAtOneInstantOverASlowLink) {
  Er1EmulatorOptions slow;
  slow.reply_delay_s = 0.02;
  Er1Emulator emulator(slow);
  Er1Driver driver(TestOptions(emulator));
  driver.Initialize();
  const auto gap_s = [&](Er1Opcode opcode) {
    const std::vector<Er1Emulator::LoggedCommand> log = emulator.log();
    for (std::size_t i = log.size() - 1; i > 0; --i) {
      if (log[i].command.opcode == opcode && log[i].command.address == kEr1RightAxis &&
          log[i - 1].command == (Er1Command{kEr1LeftAxis, opcode, 0})) {
        return std::chrono::duration<double>(log[i].received - log[i - 1].received).count();
      }
    }
    ADD_FAILURE() << "no left-then-right pair of " << static_cast<int>(opcode) << " in the log";
    return 1.0;
  };
  driver.SetWheelSpeeds(0.4, 0.3);
  EXPECT_LT(gap_s(Er1Opcode::kUpdate), 0.005);
  EXPECT_FALSE(emulator.motors_stopped());
  driver.ReadTicks();
  EXPECT_LT(gap_s(Er1Opcode::kGetCmdPos), 0.005);
  driver.Stop();
}

TEST(Er1Driver, InhibitedMotionRefusesSpeedsButStillStops) {
  Er1Emulator emulator;
  Er1Driver driver(TestOptions(emulator));
  driver.Initialize();
  driver.SetWheelSpeeds(0.1, 0.1);
  driver.InhibitMotion();
  EXPECT_THROW(driver.SetWheelSpeeds(0.2, 0.2), Er1Error);
  EXPECT_EQ(emulator.axis(1).active_velocity, driver.VelocityUnits(0.1, 1));  // unchanged
  EXPECT_EQ(driver.StopNoThrow(), "");
  EXPECT_TRUE(emulator.motors_stopped());
  EXPECT_NO_THROW(driver.SetWheelSpeeds(0.0, 0.0));
}

// A command sequence that passed the inhibition check before an emergency stop cannot
// restart a wheel after it: each SETVEL other than 0, and an UPDATE that would latch one
// sent before, is refused from then on (the race er1_fatal_stop_test once hit in CI).
TEST(Er1Driver, AfterAnInhibitionNoCommandStartsAWheel) {
  Er1Emulator emulator;
  Er1Driver driver(TestOptions(emulator));
  driver.Initialize();
  driver.Transact({kEr1RightAxis, Er1Opcode::kSetVel, 5000});  // pending, not yet latched
  driver.InhibitMotion();
  EXPECT_THROW(driver.Transact({kEr1RightAxis, Er1Opcode::kUpdate, 0}), Er1Error);
  EXPECT_THROW(driver.Transact({kEr1LeftAxis, Er1Opcode::kSetVel, 5000}), Er1Error);
  EXPECT_EQ(emulator.axis(1).active_velocity, 0);
  EXPECT_EQ(emulator.axis(0).active_velocity, 0);
  // A stop still goes out: SETVEL 0 then UPDATE.
  EXPECT_NO_THROW(driver.Transact({kEr1RightAxis, Er1Opcode::kSetVel, 0}));
  EXPECT_NO_THROW(driver.Transact({kEr1RightAxis, Er1Opcode::kUpdate, 0}));
  EXPECT_EQ(driver.StopNoThrow(), "");
  EXPECT_TRUE(emulator.motors_stopped());
}

TEST(Er1Driver, WheelSpeedsAreScaledTogetherToTheLimit) {
  Er1Emulator emulator;
  const Er1Options options = TestOptions(emulator);
  Er1Driver driver(options);
  driver.Initialize();
  driver.SetWheelSpeeds(1.0, -0.5);  // limit 0.5 m/s: becomes 0.5, -0.25
  EXPECT_EQ(emulator.axis(0).active_velocity, driver.VelocityUnits(0.5, -1));
  EXPECT_EQ(emulator.axis(1).active_velocity, driver.VelocityUnits(-0.25, 1));
  driver.Stop();
}

// Each fault: detected (the right Er1Fault), reported (text names the port and command),
// and the motors end stopped.
struct FaultCase {
  const char* name;
  Er1Fault fault;
  std::function<void(Er1Emulator&)> inject;
};

class Er1DriverFault : public ::testing::TestWithParam<FaultCase> {};

TEST_P(Er1DriverFault, IsDetectedReportedAndEndsWithMotorsStopped) {
  Er1Emulator emulator;
  const Er1Options options = TestOptions(emulator);
  Er1Driver driver(options);
  driver.Initialize();
  driver.SetWheelSpeeds(0.1, 0.1);
  ASSERT_FALSE(emulator.motors_stopped());

  GetParam().inject(emulator);
  const auto t0 = steady_clock::now();
  try {
    driver.ReadTicks();
    FAIL() << "fault not detected";
  } catch (const Er1Error& e) {
    EXPECT_EQ(e.fault(), GetParam().fault) << e.what();
    EXPECT_NE(std::string(e.what()).find(emulator.port_path()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("GETCMDPOS"), std::string::npos) << e.what();
  }
  const double detect_s = std::chrono::duration<double>(steady_clock::now() - t0).count();
  EXPECT_LT(detect_s, 3 * options.reply_timeout_s + 0.05);

  if (GetParam().fault == Er1Fault::kDisconnected) {
    EXPECT_NE(driver.StopNoThrow(), "");  // cannot reach the device: says so
    // The adapter comes back at the same path; the stop goes through then.
    ASSERT_TRUE(WaitFor([&] {
      try {
        driver.Reconnect();
        return driver.StopNoThrow().empty();
      } catch (const std::exception&) {
        return false;
      }
    }, 2.0));
  } else {
    driver.StopNoThrow();
  }
  EXPECT_TRUE(WaitFor([&] { return emulator.motors_stopped(); }, 3.0));
  // The link is usable again afterwards (once a stalled device has caught up).
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_NO_THROW(driver.ReadTicks());
}

INSTANTIATE_TEST_SUITE_P(
    Faults, Er1DriverFault,
    ::testing::Values(
        FaultCase{"CorruptChecksum", Er1Fault::kChecksum, [](Er1Emulator& e) { e.CorruptReplies(1); }},
        FaultCase{"DroppedBytes", Er1Fault::kShortReply, [](Er1Emulator& e) { e.DropReplyBytes(3); }},
        FaultCase{"DroppedCommandBytes", Er1Fault::kTimeout,
                  [](Er1Emulator& e) { e.DropCommandBytes(1); }},
        FaultCase{"Stall", Er1Fault::kTimeout, [](Er1Emulator& e) { e.Stall(1.2); }},
        FaultCase{"Disconnect", Er1Fault::kDisconnected,
                  [](Er1Emulator& e) {
                    e.Disconnect(0.5);
                    std::this_thread::sleep_for(std::chrono::milliseconds(10));
                  }}),
    [](const ::testing::TestParamInfo<FaultCase>& p) { return p.param.name; });

// The adaptive reply timeout: the configured bound until 32 round trips were measured, then
// max(floor, 4 x p99 round trip), so a lost command byte is a fault in tens of ms.
TEST(Er1DriverReplyTimeout, AdaptsToTheMeasuredRoundTripWithinFloorAndBound) {
  Er1Emulator emulator;
  const Er1Options options = TestOptions(emulator);  // bound 0.6 s, floor 30 ms
  Er1Driver driver(options);
  EXPECT_DOUBLE_EQ(driver.reply_timeout_now_s(), 0.6);
  for (int i = 0; i < 31; ++i) driver.Transact({0, Er1Opcode::kGetCmdPos, 0});
  EXPECT_DOUBLE_EQ(driver.reply_timeout_now_s(), 0.6) << "adapted before 32 round trips";
  std::vector<double> rtt;
  for (int i = 0; i < 256; ++i) {
    const auto t0 = steady_clock::now();
    driver.Transact({0, Er1Opcode::kGetCmdPos, 0});
    rtt.push_back(std::chrono::duration<double>(steady_clock::now() - t0).count());
  }
  // The window now holds exactly these 256 (measured here around each call: a little
  // more than the driver's own write-to-reply time), so 4 x their p99 bounds it above.
  std::sort(rtt.begin(), rtt.end());
  const double p99 = rtt[(rtt.size() - 1) * 99 / 100];
  const double now = driver.reply_timeout_now_s();
  std::cout << "[ timeout ] adaptive " << now * 1e3 << " ms, p99 round trip " << p99 * 1e3
            << " ms\n";
  EXPECT_GE(now, options.reply_timeout_floor_s);
  EXPECT_LE(now, std::max(options.reply_timeout_floor_s, 4 * p99) + 1e-9);
  EXPECT_LT(now, options.reply_timeout_s);

  // A lost command byte: the RCM never replies. At the adaptive deadline the stop packets
  // go out (the motors stop); the fault itself is reported at the bound.
  emulator.DropCommandBytes(1);
  const std::size_t logged = emulator.log().size();
  const auto t0 = steady_clock::now();
  EXPECT_THROW(driver.Transact({0, Er1Opcode::kGetCmdPos, 0}), Er1Error);
  const auto log = emulator.log();
  ASSERT_GT(log.size(), logged);
  EXPECT_EQ(log[logged].command, (Er1Command{kEr1LeftAxis, Er1Opcode::kSetVel, 0}));
  const double stop_s = std::chrono::duration<double>(log[logged].received - t0).count();
  std::cout << "[ timeout ] lost command byte: stop received after " << stop_s * 1e3 << " ms\n";
  EXPECT_LT(stop_s, 0.1);
  EXPECT_GE(stop_s, now - 0.002);
  EXPECT_EQ(driver.late_replies(), 0);
}

// A reply later than the adaptive deadline but within the bound (the RCM's thread starved
// for 150 ms): the motors are stopped at the deadline, the exchange still succeeds, and the
// next SetWheelSpeeds drives again.
TEST(Er1DriverReplyTimeout, ALateReplyStopsTheMotorsButIsNotAFault) {
  Er1Emulator emulator;
  Er1Driver driver(TestOptions(emulator));
  driver.Initialize();
  for (int i = 0; i < 40; ++i) driver.Transact({0, Er1Opcode::kGetCmdPos, 0});
  ASSERT_LT(driver.reply_timeout_now_s(), 0.15);
  driver.SetWheelSpeeds(0.1, 0.1);
  ASSERT_FALSE(emulator.motors_stopped());
  emulator.Stall(0.15);
  EXPECT_NO_THROW(driver.ReadTicks());
  EXPECT_EQ(driver.late_replies(), 1);
  EXPECT_TRUE(emulator.motors_stopped());
  driver.SetWheelSpeeds(0.1, 0.1);
  EXPECT_FALSE(emulator.motors_stopped());
  EXPECT_EQ(emulator.axis(0).active_velocity, driver.VelocityUnits(0.1, -1));
  EXPECT_EQ(emulator.axis(1).active_velocity, driver.VelocityUnits(0.1, 1));
  driver.Stop();
}

TEST(Er1DriverReplyTimeout, ASlowLinkRaisesTheTimeoutInsteadOfFaulting) {
  Er1EmulatorOptions slow;
  slow.reply_delay_s = 0.015;  // every reply 15 ms late: 4 x 15 ms > the 30 ms floor
  Er1Emulator emulator(slow);
  Er1Driver driver(TestOptions(emulator));
  for (int i = 0; i < 40; ++i) ASSERT_NO_THROW(driver.Transact({0, Er1Opcode::kGetCmdPos, 0}));
  EXPECT_GE(driver.reply_timeout_now_s(), 4 * 0.015);
  EXPECT_LE(driver.reply_timeout_now_s(), 0.6);
}

TEST(Er1DriverReplyTimeout, AFloorAtTheBoundKeepsTheFixedTimeout) {
  Er1Emulator emulator;
  Er1Options options = TestOptions(emulator);
  options.reply_timeout_floor_s = options.reply_timeout_s;
  Er1Driver driver(options);
  for (int i = 0; i < 40; ++i) driver.Transact({0, Er1Opcode::kGetCmdPos, 0});
  EXPECT_DOUBLE_EQ(driver.reply_timeout_now_s(), options.reply_timeout_s);
}

}  // namespace
}  // namespace nbv::hw
