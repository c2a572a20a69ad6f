#pragma once

#include <memory>
#include <string>

#include "nbv/core/backend.h"

namespace nbv {

/// Wraps `inner` and records, in folder `dir`, everything the agent reads from it, so that
/// the run can be replayed offline (`nbv run --record DIR`, then `--backend replay`):
///   calibration.yaml   the camera's rectified calibration
///   recording.csv      one row per grabbed frame: index, stamp, whether the base was idle,
///                      odometry (ring angle, X_WB as its 3x4 matrix, wheel distances),
///                      the mount X_BC, and ground truth X_WO / X_WB where `inner` has it
///   left_NNNNNN.png, right_NNNNNN.png   the frames, lossless
///   commands.csv       every RingAction executed, with the frame it was issued at
/// Rows are flushed as they are written. Throws std::runtime_error naming the folder when
/// it cannot be created or already holds a recording.
std::unique_ptr<Backend> MakeRecordingBackend(std::unique_ptr<Backend> inner,
                                              const std::string& dir);

/// Replays a recording made by MakeRecordingBackend: Grab() returns the recorded frames in
/// order (their stamps drive the clock), odometry and idleness are those recorded with
/// each frame, and Execute() moves nothing. The same recording and config therefore give
/// the same decisions every time. Grab() past the last frame throws std::runtime_error.
/// Throws std::runtime_error naming the file when the recording is missing or malformed.
std::unique_ptr<Backend> MakeReplayBackend(const std::string& dir);

/// The stamp of the last frame of the recording in `dir` (s): a replay runs at most this
/// long. Throws like MakeReplayBackend.
double RecordingDuration(const std::string& dir);

}  // namespace nbv
