// A process that drives a real Er1Base against an emulated ER-1 and then dies a given way,
// for er1_fatal_stop_test (each way of dying must still stop the motors).
//
//   er1_die_helper PORT MODE [guardian]
//
// Without "guardian" the driver runs no StopGuardian child, so the in-process handlers
// alone must stop the motors.
// It starts a long ring action, prints "driving" on stdout once the base is moving, then:
//   demand     reads one byte on stdin, then fails an NBV_DEMAND (abort)
//   terminate  reads one byte on stdin, then throws from a thread (std::terminate)
//   signal     waits to be killed by a signal (SIGHUP, SIGABRT, SIGKILL, ...)
//   sigterm    as `nbv run`: StopSignal, on the flag waits 0.5 s (a frame in progress: the
//              stop must come from the base's own handler), then stops the base and exits
//              with StopSignal's status (143)
//   second-sigint  StopSignal and a base that does not handle signals itself; the flag is
//              ignored (a long retraining), so only the second SIGINT ends the process
// Exits 99 if nothing happened within 30 s.
#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <iostream>
#include <stdexcept>
#include <string>
#include <thread>

#include "nbv/core/action_space.h"
#include "nbv/core/check.h"
#include "nbv/hw/er1_base.h"
#include "stop_signal.h"

int main(int argc, char** argv) {
  if (argc < 3 || argc > 4 || (argc == 4 && std::string(argv[3]) != "guardian")) {
    std::cerr << "usage: er1_die_helper PORT demand|terminate|signal|sigterm|second-sigint "
                 "[guardian]\n";
    return 2;
  }
  const std::string mode = argv[2];
  const rlimit no_core{0, 0};
  setrlimit(RLIMIT_CORE, &no_core);  // dying of SIGABRT must not leave core files

  nbv::cli::StopSignal stop;  // installed first, as in `nbv run`
  nbv::hw::Er1BaseOptions options;
  options.er1.serial.path = argv[1];
  options.er1.reply_timeout_s = 0.6;
  options.er1.reply_timeout_floor_s = 0.6;  // fixed: no false fault before the trigger
  options.er1.stop_guardian = argc == 4;
  options.follower.ring_radius_m = 1.0;
  options.handle_stop_signals = mode != "second-sigint";
  nbv::hw::Er1Base base(options);
  base.Execute(nbv::MakeRingAction(0.0, 1.5, 0.1, 1.0));
  std::cout << "driving" << std::endl;

  using namespace std::chrono_literals;
  const auto give_up = std::chrono::steady_clock::now() + 30s;
  if (mode == "demand" || mode == "terminate") {
    char byte = 0;
    if (::read(STDIN_FILENO, &byte, 1) != 1) return 98;
    if (mode == "demand") NBV_DEMAND(byte == 'x', "er1_die_helper: invariant broken on purpose");
    std::thread([] { throw std::runtime_error("er1_die_helper: uncaught on purpose"); }).join();
    return 97;
  }
  while (std::chrono::steady_clock::now() < give_up) {
    if (mode == "sigterm" && stop.flag()) {
      std::this_thread::sleep_for(500ms);
      base.Stop();
      return stop.exit_status();
    }
    std::this_thread::sleep_for(1ms);
  }
  return 99;
}
