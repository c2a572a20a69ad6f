#pragma once

#include <fstream>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "nbv/core/agent_records.h"
#include "nbv/experiments/run_summary.h"

namespace nbv::experiments {

/// A run's output folder (DESIGN "Outputs of a run"):
///   config.yaml     the resolved config (after --set overrides and defaults)
///   version.txt     the code version (git describe) that ran it
///   frames.csv      one row per frame: time, true pose, every model's estimate and
///                   probability, entropy; per model M also M_sd_* (standard deviations),
///                   M_ess, M_particles, M_distinct_particles and the 21 entries
///                   M_cov_<a>_<b> (a before or equal to b in x y z alpha beta gamma) of
///                   the covariance the filter reports (ModelEstimateRecord)
///   decisions.csv   one row per candidate per decision: time, candidate target angle,
///                   camera position, information gain (nan: not evaluated, as its cost
///                   exceeds H_k and it could not be chosen), whether it was chosen
///   decision_NNN.png  the left camera image at each decision (Fig. 3)
///   summary.json    RunSummary
///   fig2.png, fig3.png  figures (written by experiments/plot/nbv_figures.py)
///   frames/, features.csv, frame_details.csv  every frame's image and features, kept for
///                   the run viewer (FrameKeeper; nbv run --keep-frames, the default)
///   view.html       the run viewer (written by `nbv view`, run_viewer.h)
/// Every row is flushed as it is written, so an interrupted run leaves valid files.
class RunDirectory {
 public:
  /// Creates `dir` (and parents). Throws std::runtime_error naming the folder when it
  /// cannot be created or already holds a summary.json (a finished run is never
  /// overwritten).
  RunDirectory(const std::string& dir, const std::vector<std::string>& model_names);

  void WriteConfig(const std::string& resolved_yaml);
  void WriteFrame(const FrameRecord& frame);
  void WriteDecision(const DecisionRecord& decision);
  void WriteDecisionImage(int decision, const cv::Mat& left_bgr);
  /// Written last: its presence marks a run as finished (sweeps skip such trials).
  void WriteSummary(const RunSummary& summary);

  const std::string& dir() const { return dir_; }

 private:
  std::string dir_;
  std::vector<std::string> model_names_;
  std::ofstream frames_;
  std::ofstream decisions_;
};

}  // namespace nbv::experiments
