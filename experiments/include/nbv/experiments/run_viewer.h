#pragma once

#include <string>

namespace nbv::experiments {

/// Where `nbv view` finds what it puts in a page.
struct ViewOptions {
  /// The charting library, plotly.js as Debian's python3-plotly ships it (found by CMake;
  /// NBV_PLOTLY_JS). Embedded in every run page; a sweep's trial pages share one copy.
  std::string plotly_js = DefaultPlotlyJs();
  /// The page templates and their scripts (experiments/viewer/).
  std::string viewer_dir = DefaultViewerDir();

  static std::string DefaultPlotlyJs();
  static std::string DefaultViewerDir();
};

/// Writes RUN_DIR/view.html, the run viewer (the paper's Fig. 3, live): one page that opens
/// from the file system with no server and no network — the library, the data of
/// frames.csv, decisions.csv, summary.json, config.yaml and (from `nbv run --keep-frames`)
/// every frame's JPEG, features.csv and frame_details.csv are all inside it. Returns the
/// page's path. Throws std::runtime_error naming the file and value for a run directory it
/// cannot read (no frames.csv, a cell that is not a number, summary.json that is not JSON).
std::string WriteRunView(const std::string& run_dir, const ViewOptions& options = {});

/// Writes SWEEP_DIR/view.html, a sweep's index page (summary.csv as a table, Fig. 4 as a
/// chart, a link to each trial's page) and every trial's page, trials/<id>/view.html; the
/// trial pages load the library from one copy in SWEEP_DIR instead of embedding it.
/// Returns the index page's path. Throws std::runtime_error as WriteRunView does.
std::string WriteSweepView(const std::string& sweep_dir, const ViewOptions& options = {});

/// WriteRunView for a run directory (it has frames.csv), WriteSweepView for a sweep
/// directory (it has trials/); throws std::runtime_error naming the folder otherwise.
std::string WriteView(const std::string& dir, const ViewOptions& options = {});

/// Standard base64 (RFC 4648, with padding) of `bytes`: how the pages embed images.
std::string Base64(const std::string& bytes);

/// The version in plotly.js's banner ("* plotly.js v2.6.3"); throws std::runtime_error
/// naming `path` when the file has no such banner.
std::string PlotlyVersion(const std::string& js_text, const std::string& path);

}  // namespace nbv::experiments
