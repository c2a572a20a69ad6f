#pragma once

#include <string>

#include <CLI/CLI.hpp>

namespace nbv::cli {

/// Each Add*Command registers one `nbv` subcommand on `app`. When the subcommand runs, its
/// callback stores the process exit status in `status` (0 success, non-zero failure).

void AddDoctorCommand(CLI::App& app, int& status);
/// `nbv run CONFIG [--backend B] [--set k=v]... [--out DIR]` (run_command.cc, issue 6).
void AddRunCommand(CLI::App& app, int& status);
/// `nbv sweep CONFIG --trials N [--jobs J] [--shard K/N] [--out DIR]` (sweep_command.cc).
void AddSweepCommand(CLI::App& app, int& status);
/// `nbv render CONFIG --out DIR [--frames N] [--set k=v]... [--drive-to RAD [--speed MPS]]`:
/// the scene of an experiment config (render_command.cc).
void AddRenderCommand(CLI::App& app, int& status);
/// `nbv features --left L --right R [--calib C] --out F.csv` (features_command.cc).
void AddFeaturesCommand(CLI::App& app, int& status);
/// `nbv train --models M.yaml --out DB [...]` (train_command.cc).
void AddTrainCommand(CLI::App& app, int& status);
/// `nbv calibrate --left GLOB --right GLOB --board COLSxROWS --square M --out F.yaml`
/// (calibrate_command.cc, issue 7).
void AddCalibrateCommand(CLI::App& app, int& status);
/// `nbv view DIR`: DIR/view.html for a run or a sweep (view_command.cc, issue 15).
void AddViewCommand(CLI::App& app, int& status);


}  // namespace nbv::cli
