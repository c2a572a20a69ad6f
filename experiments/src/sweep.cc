#include "nbv/experiments/sweep.h"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <regex>
#include <sstream>
#include <stdexcept>

#include "nbv/experiments/nees.h"

namespace nbv::experiments {
namespace fs = std::filesystem;

std::string TrialSpec::id() const {
  return true_model + "__" + planner + "__s" + std::to_string(seed);
}

std::vector<TrialSpec> PlanTrials(const std::vector<std::string>& models,
                                  const std::vector<std::string>& planners,
                                  int trials_per_model, std::uint64_t base_seed) {
  if (models.empty()) throw std::invalid_argument("sweep: the model set has no models");
  if (planners.empty()) throw std::invalid_argument("sweep: no planners listed");
  if (trials_per_model < 1) {
    throw std::invalid_argument("sweep: --trials " + std::to_string(trials_per_model) +
                                " must be >= 1");
  }
  std::vector<TrialSpec> trials;
  for (const std::string& planner : planners) {
    for (const std::string& model : models) {
      for (int s = 0; s < trials_per_model; ++s) {
        TrialSpec t;
        t.index = static_cast<int>(trials.size());
        t.true_model = model;
        t.planner = planner;
        t.seed = base_seed + static_cast<std::uint64_t>(s);
        trials.push_back(t);
      }
    }
  }
  return trials;
}

Shard ParseShard(const std::string& text) {
  std::smatch m;
  static const std::regex kShard(R"(^\s*(\d+)\s*/\s*(\d+)\s*$)");
  if (!std::regex_match(text, m, kShard)) {
    throw std::invalid_argument("--shard '" + text + "': expected K/N, e.g. 2/8");
  }
  Shard s;
  s.index = std::stoi(m[1]);
  s.count = std::stoi(m[2]);
  if (s.count < 1 || s.index < 1 || s.index > s.count) {
    throw std::invalid_argument("--shard '" + text + "': need 1 <= K <= N");
  }
  return s;
}

namespace {

bool Finished(const fs::path& trial_dir) { return fs::exists(trial_dir / "summary.json"); }

pid_t Launch(const SweepOptions& o, const TrialSpec& t, const fs::path& trial_dir) {
  std::vector<std::string> args = {o.nbv_executable, "run", o.config_path, "--out",
                                   trial_dir.string(), "--set", "true_model=" + t.true_model,
                                   "--set", "planner.kind=" + t.planner, "--set",
                                   "seed=" + std::to_string(t.seed), "--no-figures",
                                   o.keep_frames ? "--keep-frames" : "--no-keep-frames"};
  for (const std::string& s : o.overrides) {
    args.push_back("--set");
    args.push_back(s);
  }
  const fs::path log = trial_dir.string() + ".log";
  // A trial that died half-way is rerun from scratch.
  fs::remove_all(trial_dir);
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("sweep: fork failed");
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      dup2(fd, STDOUT_FILENO);
      dup2(fd, STDERR_FILENO);
      close(fd);
    }
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    std::perror("sweep: execv");
    _exit(127);
  }
  return pid;
}

// A minimal reader for the summary.json that ToJson writes: one top-level key a line.
// Lines inside a nested object (the profile's stages) are skipped.
std::map<std::string, std::string> ReadFlatJson(const fs::path& path) {
  std::ifstream in(path);
  std::map<std::string, std::string> out;
  static const std::regex kLine(R"RE(^\s*"([^"]+)"\s*:\s*(.*?),?\s*$)RE");
  int depth = 0;  // of the line's start: 1 inside the summary's braces
  for (std::string line; std::getline(in, line);) {
    const int line_depth = depth;
    depth += static_cast<int>(std::count(line.begin(), line.end(), '{')) -
             static_cast<int>(std::count(line.begin(), line.end(), '}'));
    std::smatch m;
    if (line_depth != 1 || !std::regex_match(line, m, kLine)) continue;
    std::string v = m[2];
    if (v.size() >= 2 && v.front() == '"' && v.back() == '"') v = v.substr(1, v.size() - 2);
    out[m[1]] = v;
  }
  return out;
}

double Mean(const std::vector<double>& v) {
  if (v.empty()) return NAN;
  double s = 0;
  for (double x : v) s += x;
  return s / v.size();
}

double Median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string Fmt(double v, int digits = 3) {
  if (std::isnan(v)) return "n/a";
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.*f", digits, v);
  return buf;
}

// A NEES, which spans 1 to 1e12 and more: three significant digits.
std::string FmtNees(double v) {
  if (std::isnan(v)) return "n/a";
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.3g", v);
  return buf;
}

// "k/n (p%)", or "n/a" when no trial reported the quantity (n = 0, older summaries).
std::string Share(int k, int n) {
  if (n == 0) return "n/a";
  std::ostringstream os;
  os << k << "/" << n << " (" << Fmt(100.0 * k / n, 0) << "%)";
  return os.str();
}

using Row = std::map<std::string, std::string>;

// A value a summary reported (not missing, not null).
bool Has(const Row& row, const std::string& key) {
  const auto it = row.find(key);
  return it != row.end() && !it->second.empty() && it->second != "null";
}

// The calibration columns of one planner's row (RunSummary's first-identification,
// wrong-confidence and NEES fields); trials whose summary lacks a field are left out of it.
std::string CalibrationColumns(const std::vector<Row>& list) {
  int first_reported = 0, first_correct = 0, wrong_reported = 0, wrong_confident = 0;
  std::vector<double> max_wrong;
  double nees_weighted = 0.0;
  int nees_frames = 0;
  for (const Row& row : list) {
    // Reported when present, null included (never identified: not correct). Empty: the
    // summary has no such key (the CSV writer fills in missing keys with "").
    const auto first = row.find("first_identification_correct");
    if (first != row.end() && !first->second.empty()) {
      ++first_reported;
      first_correct += first->second == "true" ? 1 : 0;
    }
    if (Has(row, "max_wrong_probability")) {
      const double threshold =
          Has(row, "identify_threshold") ? std::stod(row.at("identify_threshold")) : 0.95;
      const double p = std::stod(row.at("max_wrong_probability"));
      ++wrong_reported;
      wrong_confident += p >= threshold ? 1 : 0;
      max_wrong.push_back(p);
    }
    if (Has(row, "pose_nees_mean") && Has(row, "pose_nees_frames")) {
      const int n = std::stoi(row.at("pose_nees_frames"));
      nees_weighted += std::stod(row.at("pose_nees_mean")) * n;
      nees_frames += n;
    }
  }
  std::ostringstream os;  // (a stream: g++ 12 warns falsely on "literal" + std::string)
  os << Share(first_correct, first_reported) << " | ";
  if (wrong_reported > 0) os << wrong_confident << "/" << wrong_reported;
  else os << "n/a";
  os << " | " << Fmt(Mean(max_wrong), 3) << " | ";
  if (nees_frames > 0) {
    const NeesBand b = MeanNeesBand(nees_frames);
    os << FmtNees(nees_weighted / nees_frames) << " | [" << Fmt(b.low, 3) << ", "
       << Fmt(b.high, 3) << "] (" << nees_frames << " frames)";
  } else {
    os << "n/a | n/a";
  }
  return os.str();
}

}  // namespace

SweepResult RunSweep(const SweepOptions& o, const std::vector<TrialSpec>& trials) {
  if (o.jobs < 1) throw std::invalid_argument("sweep: --jobs " + std::to_string(o.jobs) + " must be >= 1");
  if (access(o.nbv_executable.c_str(), X_OK) != 0) {
    throw std::runtime_error("sweep: cannot execute '" + o.nbv_executable + "'");
  }
  const fs::path trials_dir = fs::path(o.out_dir) / "trials";
  fs::create_directories(trials_dir);
  SweepResult r;
  std::vector<TrialSpec> todo;
  for (const TrialSpec& t : trials) {
    if (!o.shard.Contains(t.index)) continue;
    ++r.planned;
    if (Finished(trials_dir / t.id())) {
      ++r.skipped;
    } else {
      todo.push_back(t);
    }
  }
  std::cerr << "sweep: " << r.planned << " trials in shard " << o.shard.index << "/"
            << o.shard.count << ", " << r.skipped << " already finished, " << todo.size()
            << " to run with " << o.jobs << " job(s)\n";
  std::map<pid_t, TrialSpec> running;
  size_t next = 0;
  int done = 0;
  while (next < todo.size() || !running.empty()) {
    while (next < todo.size() && static_cast<int>(running.size()) < o.jobs) {
      const TrialSpec& t = todo[next++];
      running[Launch(o, t, trials_dir / t.id())] = t;
      ++r.launched;
    }
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    if (pid < 0) break;
    auto it = running.find(pid);
    if (it == running.end()) continue;
    ++done;
    const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0 &&
                    Finished(trials_dir / it->second.id());
    if (!ok) ++r.failed;
    std::cerr << "sweep: [" << done << "/" << todo.size() << "] " << it->second.id()
              << (ok ? " done" : " FAILED (see " + (trials_dir / it->second.id()).string() + ".log)")
              << "\n";
    running.erase(it);
  }
  if (o.write_summary) WriteSweepSummary(o.out_dir);
  return r;
}

std::string WriteSweepSummary(const std::string& out_dir) {
  const fs::path trials_dir = fs::path(out_dir) / "trials";
  std::vector<std::map<std::string, std::string>> rows;
  if (fs::exists(trials_dir)) {
    std::vector<fs::path> dirs;
    for (const auto& e : fs::directory_iterator(trials_dir)) {
      if (e.is_directory() && Finished(e.path())) dirs.push_back(e.path());
    }
    std::sort(dirs.begin(), dirs.end());
    for (const fs::path& d : dirs) {
      auto row = ReadFlatJson(d / "summary.json");
      row["trial"] = d.filename().string();
      rows.push_back(row);
    }
  }
  const std::vector<std::string> columns = {
      "trial", "planner", "true_model", "identified_model", "seed", "p_true_final",
      "decisions_to_identify", "time_to_identify_s", "decisions", "position_error_m",
      "orientation_error_rad", "simulated_duration_s", "wall_time_s",
      "first_identified_model", "first_identified_s", "first_identification_correct",
      "max_wrong_probability", "wrong_confident_s", "pose_nees_mean", "pose_nees_frames",
      "pose_nees_band_low", "pose_nees_band_high", "min_true_ess", "min_true_ess_fraction",
      "min_true_distinct_particles", "reinitializations", "ended_by", "held_model"};
  {
    std::ofstream csv(fs::path(out_dir) / "summary.csv");
    for (size_t i = 0; i < columns.size(); ++i) csv << (i ? "," : "") << columns[i];
    csv << "\n";
    for (auto& row : rows) {
      for (size_t i = 0; i < columns.size(); ++i) {
        const std::string v = row[columns[i]];
        csv << (i ? "," : "") << (v == "null" ? "" : v);
      }
      csv << "\n";
    }
  }
  std::map<std::string, std::vector<std::map<std::string, std::string>>> by_planner;
  for (auto& row : rows) by_planner[row["planner"]].push_back(row);
  std::ostringstream md;
  md << "| planner | trials | identified | mean decisions | median decisions "
        "| mean decisions, all trials | mean time (s) | median time (s) "
        "| mean position error (m) | mean orientation error (rad) "
        "| first identification correct | wrong model >= threshold | mean max P(wrong) "
        "| mean NEES | NEES 95% band |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (auto& [planner, list] : by_planner) {
    int identified = 0;
    std::vector<double> decisions, all_decisions, times, pos, ori;
    for (auto& row : list) {
      const bool ok = row["identified_model"] == row["true_model"] &&
                      row["decisions_to_identify"] != "null";
      identified += ok ? 1 : 0;
      if (row["decisions_to_identify"] != "null") decisions.push_back(std::stod(row["decisions_to_identify"]));
      // A trial that never identified counts with every decision it made: a lower bound.
      const std::string& made = ok ? row["decisions_to_identify"] : row["decisions"];
      if (!made.empty() && made != "null") all_decisions.push_back(std::stod(made));
      if (row["time_to_identify_s"] != "null") times.push_back(std::stod(row["time_to_identify_s"]));
      if (row["position_error_m"] != "null" && !row["position_error_m"].empty()) pos.push_back(std::stod(row["position_error_m"]));
      if (row["orientation_error_rad"] != "null" && !row["orientation_error_rad"].empty()) ori.push_back(std::stod(row["orientation_error_rad"]));
    }
    md << "| " << planner << " | " << list.size() << " | " << identified << "/" << list.size()
       << " (" << Fmt(100.0 * identified / list.size(), 0) << "%) | " << Fmt(Mean(decisions), 2)
       << " | " << Fmt(Median(decisions), 1) << " | " << Fmt(Mean(all_decisions), 2) << " | "
       << Fmt(Mean(times), 1) << " | "
       << Fmt(Median(times), 1) << " | " << Fmt(Mean(pos), 4) << " | " << Fmt(Mean(ori), 4)
       << " | " << CalibrationColumns(list) << " |\n";
  }
  md << "\nDecisions and times are to the first frame with P(true) >= the identification "
        "threshold, over the trials that reached it; \"all trials\" counts a trial that never "
        "did with all the decisions it made (a lower bound on what it needed).\n"
        "\nFirst identification correct: trials whose first model to reach the threshold, "
        "right or wrong, was the true one (a trial that never reached it counts as not "
        "correct). Wrong model >= threshold: trials in which any wrong model reached it. "
        "Mean NEES: the true model's pose NEES pooled over the tracked frames of all trials "
        "(each trial's pose_nees_mean weighted by its pose_nees_frames); a consistent filter "
        "lies in the 95% band of the chi-square mean for that many frames (6 dof).\n";
  int held = 0;
  for (auto& row : rows) held += row["ended_by"] == "identified_hold" ? 1 : 0;
  md << "\nEnded by the stopping rule (stop.rule: identified, a model held P >= the threshold "
        "for stop.hold_s): "
     << held << " of " << rows.size() << " trials; the others ran to duration_s (ended_by "
        "in summary.csv). A stopped trial is the start of the full one: identification, "
        "decisions and times are the same, but its NEES and final pose errors are over the "
        "trial up to the stop.\n";
  std::ofstream(fs::path(out_dir) / "summary.md") << md.str();
  return md.str();
}

}  // namespace nbv::experiments
