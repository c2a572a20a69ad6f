#pragma once

#include <string>

namespace nbv::hw {

/// Whether libdc1394 (IEEE-1394 cameras, the BumbleBee2) can be used on this machine.
struct Dc1394Info {
  bool library_ok = false;  ///< dc1394_new() succeeded (a 1394 stack is reachable)
  int cameras = 0;          ///< cameras enumerated on the bus
  std::string detail;       ///< a human-readable explanation
};

/// Probes libdc1394 without opening any camera. Never throws.
Dc1394Info QueryDc1394();

}  // namespace nbv::hw
