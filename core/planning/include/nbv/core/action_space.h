#pragma once

#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "nbv/core/name_value.h"
#include "nbv/core/odometry.h"
#include "nbv/core/ring_action.h"
#include "nbv/core/ring_geometry.h"

namespace nbv {

/// One candidate control action u+_m and where it takes the camera.
struct CandidateAction {
  RingAction ring;  ///< the command (ring action spaces; zero for others)
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();  ///< predicted base pose at the end
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();  ///< predicted camera pose at the end
  double travel_m = 0.0;    ///< path length (m)
  double duration_s = 0.0;  ///< time to execute (s)
  double cost = 0.0;        ///< action cost (bits, subtracted from the information gain)
  std::string label;        ///< for logs, e.g. "ring +30deg"
};

/// The set of control actions available from the robot's current state
/// (calcPossibleControlActions, Algorithm 1 line 5). Must not assume a ring: it only
/// produces candidate actions and the camera pose each reaches.
class ActionSpace {
 public:
  virtual ~ActionSpace() = default;
  /// Candidates from the state in `odometry`. Throws std::logic_error if an implementation
  /// returns none (an empty action set is a configuration error).
  std::vector<CandidateAction> Candidates(const Odometry& odometry) const;
  std::string name() const { return DoName(); }

 protected:
  virtual std::vector<CandidateAction> DoCandidates(const Odometry& odometry) const = 0;
  virtual std::string DoName() const = 0;
};

struct RingActionSpaceOptions {
  double ring_radius_m = 1.0;       ///< R (m), > 0
  int num_positions = 36;           ///< candidate ring positions, evenly spaced, >= 1
  bool include_current = true;      ///< position 0 ("stay") is a candidate
  double speed_mps = 0.1;           ///< |linear speed| along the ring (m/s), > 0
  double cost_per_m = 0.0;          ///< lambda: cost (bits) per metre travelled, >= 0
  Eigen::Isometry3d X_BC = DefaultRingCameraMount();  ///< camera mount, must be rigid

  /// The fields and their ranges (name_value.h): the one place each range is written.
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(NBV_NVP(ring_radius_m), Bounds{kAboveZero, kFiniteMax});
    a->Visit(NBV_NVP(num_positions), Bounds{1, 3600});
    a->Visit(NBV_NVP(include_current));
    a->Visit(NBV_NVP(speed_mps), Bounds{0.01, 0.5});
    a->Visit(NBV_NVP(cost_per_m), Bounds{0.0, 1e6});
    a->Visit(NBV_NVP(X_BC));
  }

  /// Throws std::invalid_argument naming the field and value outside the Bounds
  /// Serialize lists, num_positions < 2 without include_current, or a non-rigid X_BC.
  void Validate() const;
};

/// The paper's action set (Sec. IV-A): a discrete set of wheel-speed / turn-rate commands
/// that take the robot to evenly spaced positions along the ring, the current one
/// included, each by the shorter way round. Candidate m ends at ring angle
/// theta + 2 pi m / num_positions (theta from odometry.ring_angle_rad).
class RingActionSpace : public ActionSpace {
 public:
  explicit RingActionSpace(const RingActionSpaceOptions& options);
  const RingActionSpaceOptions& options() const { return options_; }

 protected:
  std::vector<CandidateAction> DoCandidates(const Odometry& odometry) const override;
  std::string DoName() const override { return "ring"; }

 private:
  RingActionSpaceOptions options_;
};

}  // namespace nbv
