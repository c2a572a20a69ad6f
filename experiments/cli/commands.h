#pragma once

#include <string>

#include <CLI/CLI.hpp>

namespace nbv::cli {

/// Each Add*Command registers one `nbv` subcommand on `app`. When the subcommand runs, its
/// callback stores the process exit status in `status` (0 success, 1 failure, 2 not built).

void AddDoctorCommand(CLI::App& app, int& status);
/// `nbv render CONFIG --out DIR [--frames N]` (render_command.cc).
void AddRenderCommand(CLI::App& app, int& status);
/// `nbv features --left L --right R [--calib C] --out F.csv` (features_command.cc).
void AddFeaturesCommand(CLI::App& app, int& status);
/// `nbv calibrate --left GLOB --right GLOB --board COLSxROWS --square M --out F.yaml`
/// (calibrate_command.cc, issue 7).
void AddCalibrateCommand(CLI::App& app, int& status);

/// A subcommand whose implementation has not landed yet: it accepts any arguments,
/// says so on stderr, and exits with status 2. It never reports success.
void AddNotBuiltCommand(CLI::App& app, const std::string& name, const std::string& summary,
                        const std::string& tracked_by, int& status);

}  // namespace nbv::cli
