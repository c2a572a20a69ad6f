#include "nbv/experiments/experiment_runner.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include "nbv/core/agent.h"
#include "nbv/core/baseline_planners.h"
#include "nbv/core/next_best_view_planner.h"
#include "nbv/core/ring_training_stage.h"
#include "nbv/core/stereo_feature_extractor.h"
#include "nbv/core/training.h"
#include "nbv/experiments/frame_keeper.h"
#include "nbv/experiments/run_directory.h"
#include "nbv/experiments/stop_rule.h"
#include "nbv/hw/hw_backend.h"
#include "nbv/core/recording.h"
#include "nbv/sim/sim_backend.h"

namespace nbv::experiments {
namespace fs = std::filesystem;

namespace {

// Writes every record to the run directory and keeps them for the summary; feeds each
// frame to the stopping rule. Its own time is the stage "records".
class RunRecorder final : public AgentObserver {
 public:
  RunRecorder(RunDirectory& dir, const ExperimentConfig& config, bool progress,
              StopRule& stop_rule, StageTimes* times)
      : dir_(dir), config_(config), progress_(progress), stop_rule_(stop_rule),
        times_(times), start_(std::chrono::steady_clock::now()) {}

  void OnFrame(const FrameRecord& record) override {
    const ScopedStageTimer timer(times_, "records");
    dir_.WriteFrame(record);
    frames_.push_back(record);
    stop_rule_.Observe(record);
    const double wall = WallSeconds();
    if (progress_ && wall - last_print_ >= 1.0) {
      last_print_ = wall;
      PrintProgress(record);
    }
  }
  void OnMeasurement(const FrameRecord& record, const StereoFrame& frame,
                     const Measurement& measurement,
                     const std::vector<std::vector<FeatureMatch>>& matches,
                     const Eigen::Isometry3d& X_WC) override {
    const ScopedStageTimer timer(times_, "records");
    if (keeper_) keeper_->Keep(record, frame.left, measurement, matches, X_WC);
  }
  /// Keeps the frames for the run viewer from now on.
  void KeepFrames(std::unique_ptr<FrameKeeper> keeper) { keeper_ = std::move(keeper); }
  void OnDecision(const DecisionRecord& record, const cv::Mat& left) override {
    const ScopedStageTimer timer(times_, "records");
    dir_.WriteDecision(record);
    dir_.WriteDecisionImage(record.decision, left);
    decisions_.push_back(record);
  }
  void PrintProgress(const FrameRecord& r) const {
    std::ostringstream os;
    os.precision(3);
    os << "\rnbv run: t = " << r.stamp_s << " / " << config_.duration_s << " s, "
       << decisions_.size() << " decisions, H = " << r.entropy_bits << " bits, P =";
    for (size_t i = 0; i < r.models.size(); ++i) {
      os << " " << config_.model_set.models[i].name << ":" << r.models[i].probability;
    }
    std::cerr << os.str() << "   " << std::flush;
  }
  double WallSeconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  const std::vector<FrameRecord>& frames() const { return frames_; }
  const std::vector<DecisionRecord>& decisions() const { return decisions_; }

 private:
  RunDirectory& dir_;
  const ExperimentConfig& config_;
  bool progress_;
  StopRule& stop_rule_;
  StageTimes* times_;
  std::chrono::steady_clock::time_point start_;
  double last_print_ = -1e9;
  std::vector<FrameRecord> frames_;
  std::vector<DecisionRecord> decisions_;
  std::unique_ptr<FrameKeeper> keeper_;
};

// Agent::Run with the stopping rule: frames until the duration passes, `stop` turns true
// (checked before every frame) or the rule is met (after the frame that met it, its
// decision included).
// `fault`: the base's fault message when it ended the run (a robot that faulted while the
// agent was not moving it: the next frame ends the run, not the next action it refuses).
RunEnd RunAgent(Agent& agent, AgentObserver& observer, const StopRule& rule,
                const MobileBase& base, std::string* fault, const std::atomic<bool>* stop) {
  const auto done = [&rule, &base] { return rule.met() || base.fault_message().has_value(); };
  switch (agent.Run(&observer, stop, done)) {
    case Agent::RunEnd::kStopped:
      return RunEnd::kInterrupted;
    case Agent::RunEnd::kDone:
      if (std::optional<std::string> message = base.fault_message()) {
        *fault = *message;
        return RunEnd::kFault;
      }
      return RunEnd::kIdentifiedHold;
    case Agent::RunEnd::kDuration:
      break;
  }
  return RunEnd::kDuration;
}

}  // namespace

std::unique_ptr<Backend> MakeBackend(const ExperimentConfig& config) {
  switch (config.backend) {
    case BackendKind::kSim:
      return sim::MakeSimBackend(config.sim);
    case BackendKind::kHw:
      return hw::MakeHwBackend(config.hw);
    case BackendKind::kReplay:
      return MakeReplayBackend(config.replay_dir);
  }
  throw std::runtime_error("unknown backend");
}

namespace {

// Prints training progress (when `verbose`) and cancels training, by throwing
// RunInterrupted, once `stop` is set: the callback runs after every training view.
TrainingProgressCallback TrainingProgressPrinter(bool verbose, const std::atomic<bool>* stop) {
  return [verbose, stop](const TrainingProgress& p) {
    if (stop != nullptr && stop->load()) {
      if (verbose) std::cerr << "\n";
      throw RunInterrupted("interrupted while training the model database (nothing saved)");
    }
    if (!verbose) return;
    if (p.model_done) {
      std::cerr << "\rnbv train: " << p.model_name << " done, " << p.model_features
                << " features                    \n";
    } else {
      std::cerr << "\rnbv train: model " << p.model + 1 << "/" << p.num_models << " ("
                << p.model_name << "), view " << p.view << "/" << p.num_views << ", "
                << p.view_features << " features" << std::flush;
    }
  };
}

ModelDatabase SaveDatabase(ModelDatabase database, const std::string& out_path) {
  fs::create_directories(fs::absolute(out_path).parent_path());
  database.Save(out_path);
  return database;
}

}  // namespace

void CheckDatabaseOutputPath(const std::string& path) {
  const std::string what = "model database output '" + path + "'";
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    throw std::runtime_error(what + " is a directory; give a file path, e.g. " +
                             (fs::path(path) / "models.nbvdb").string());
  }
  const fs::path folder = fs::absolute(path).parent_path();
  fs::create_directories(folder, ec);
  if (ec) {
    throw std::runtime_error(what + ": cannot create its folder '" + folder.string() +
                             "': " + ec.message());
  }
  // Writing a file is the only honest test (permissions, read-only mounts, root).
  const fs::path probe = folder / (".nbv-write-test-" + std::to_string(::getpid()));
  const bool writable = static_cast<bool>(std::ofstream(probe));
  fs::remove(probe, ec);
  if (!writable) {
    throw std::runtime_error(what + ": its folder '" + folder.string() +
                             "' is not writable; train into a writable place (--out, or the "
                             "config's database:)");
  }
}

ModelDatabase TrainDatabase(const ExperimentConfig& config, const std::string& out_path,
                            bool verbose, const std::atomic<bool>* stop) {
  CheckDatabaseOutputPath(out_path);
  if (config.backend == BackendKind::kHw) {
    std::unique_ptr<Backend> robot = MakeBackend(config);
    return TrainDatabaseOnRing(config, out_path, verbose, *robot, StdinOperatorPrompt(), stop);
  }
  if (config.backend != BackendKind::kSim) {
    throw std::runtime_error("nbv train: backend '" + ToString(config.backend) +
                             "' cannot train (use sim or hw)");
  }
  // Training views without pixel noise: shared faces then render identically for every
  // model and train to the same features.
  sim::SimOptions clean = config.sim;
  clean.pixel_noise_sigma = 0.0;
  std::unique_ptr<TrainingStage> stage = sim::MakeSimTrainingStage(clean);
  return SaveDatabase(TrainModelDatabase(config.model_set, *stage, config.training,
                                         TrainingProgressPrinter(verbose, stop)),
                      out_path);
}

TrainingOptions RingTrainingOptions(const ExperimentConfig& config) {
  TrainingOptions training = config.training;
  training.X_WO = Eigen::Isometry3d::Identity();
  training.X_WO.translation().z() = config.hw_training.object_height_m;
  return training;
}

ModelDatabase TrainDatabaseOnRing(const ExperimentConfig& config, const std::string& out_path,
                                  bool verbose, Backend& backend, const OperatorPrompt& prompt,
                                  const std::atomic<bool>* stop) {
  CheckDatabaseOutputPath(out_path);
  const TrainingOptions training = RingTrainingOptions(config);
  const RingTrainingStageOptions& ring = config.hw_training.stage;
  // Every view must be one the ring reaches: find out before the operator places a model.
  for (const Eigen::Isometry3d& view : TrainingViewpoints(training)) {
    CheckRingTrainingView(training.X_WO * view, backend.X_BC(), ring);
  }
  std::unique_ptr<TrainingStage> stage = MakeRingTrainingStage(backend, ring, prompt);
  return SaveDatabase(
      TrainModelDatabase(config.model_set, *stage, training, TrainingProgressPrinter(verbose, stop)),
      out_path);
}

OperatorPrompt StdinOperatorPrompt() {
  return [](const std::string& instruction) {
    std::cerr << "\nnbv train: " << instruction << "; press Enter when done" << std::endl;
    std::string line;
    if (!std::getline(std::cin, line)) {
      throw std::runtime_error("nbv train: standard input closed while waiting for the "
                               "operator (" + instruction + ")");
    }
  };
}

ModelDatabase PrepareDatabase(const ExperimentConfig& config, bool verbose,
                              const std::atomic<bool>* stop) {
  // In simulation a database trained with other training options is retrained; a robot
  // uses whatever database was trained for its model set (in simulation or on the ring).
  const std::string stale =
      config.backend == BackendKind::kSim
          ? DatabaseStaleReason(config.database_path, config.model_set, config.training)
          : DatabaseStaleReason(config.database_path, config.model_set);
  if (stale.empty()) return ModelDatabase::Load(config.database_path);
  if (config.backend != BackendKind::kSim) {
    throw std::runtime_error("model database '" + config.database_path + "': " + stale +
                             "; train it first (nbv train) — automatic training runs in "
                             "simulation only");
  }
  CheckDatabaseOutputPath(config.database_path);
  if (verbose) std::cerr << "nbv: training the model database (" << stale << ")\n";
  return TrainDatabase(config, config.database_path, verbose, stop);
}

std::unique_ptr<ActionPlanner> MakePlanner(const ExperimentConfig& config,
                                           const ModelDatabase& database,
                                           const Eigen::Isometry3d& X_BC) {
  RingActionSpaceOptions ring = config.planner.ring;
  ring.X_BC = X_BC;
  auto actions = std::make_unique<RingActionSpace>(ring);
  const std::string& kind = config.planner.kind;
  if (kind == "information_gain") {
    return std::make_unique<NextBestViewPlanner>(std::move(actions), config.planner.nbv);
  }
  if (kind == "random") return std::make_unique<RandomPlanner>(std::move(actions), config.seed);
  if (kind == "fixed_sweep") {
    return std::make_unique<FixedSweepPlanner>(std::move(actions), config.planner.fixed_sweep_step_rad);
  }
  if (kind == "greedy") return std::make_unique<GreedyMostLikelyPlanner>(database, std::move(actions));
  throw std::runtime_error("planner.kind '" + kind + "' is not one of: information_gain, "
                           "random, fixed_sweep, greedy");
}

std::vector<std::string> DrawFigures(const std::string& mode, const std::string& dir) {
  const std::string python = "/usr/bin/python3";
  const std::string script = std::string(NBV_SOURCE_DIR) + "/experiments/plot/nbv_figures.py";
  if (!fs::exists(python)) {
    throw std::runtime_error("figures: " + python + " not found (install python3-matplotlib)");
  }
  const std::string command = python + " '" + script + "' " + mode + " '" + dir + "' 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) throw std::runtime_error("figures: cannot run " + command);
  std::string output;
  char buffer[512];
  while (fgets(buffer, sizeof(buffer), pipe) != nullptr) output += buffer;
  const int status = pclose(pipe);
  if (status != 0) throw std::runtime_error("figures: " + script + " failed:\n" + output);
  std::vector<std::string> paths;
  std::istringstream lines(output);
  for (std::string line; std::getline(lines, line);) {
    if (line.size() > 4 && line.substr(line.size() - 4) == ".png") paths.push_back(line);
  }
  return paths;
}

RunOutcome RunExperiment(const ExperimentConfig& config, const RunOptions& options,
                         const std::atomic<bool>* stop) {
  return RunExperiment(config, options, nullptr, stop);
}

RunOutcome RunExperiment(const ExperimentConfig& config, const RunOptions& options,
                         std::unique_ptr<Backend> backend, const std::atomic<bool>* stop) {
  const auto wall_start = std::chrono::steady_clock::now();
  RunProfile profile;
  StageTimes* times = options.profile ? &profile.stages : nullptr;
  // "setup": database, run directory, backend, planner and agent (listed first).
  const int setup_stage = times != nullptr ? times->Register("setup") : -1;
  const ModelDatabase database = PrepareDatabase(config, options.progress, stop);
  if (stop != nullptr && stop->load()) {
    throw RunInterrupted("interrupted before the run started (no run directory written)");
  }

  std::vector<std::string> names;
  for (const ModelSpec& m : config.model_set.models) names.push_back(m.name);
  RunDirectory dir(options.out_dir, names);
  dir.WriteConfig(config.resolved_yaml);

  if (!backend) backend = MakeBackend(config);
  if (auto* sim = dynamic_cast<sim::SimBackend*>(backend.get())) sim->set_stage_times(times);
  if (!options.record_dir.empty()) {
    backend = MakeRecordingBackend(std::move(backend), options.record_dir);
  }
  const std::unique_ptr<ActionPlanner> planner = MakePlanner(config, database, backend->X_BC());
  const StereoFeatureExtractor extractor(config.training.features);

  AgentOptions agent_options;
  agent_options.duration_s = config.duration_s;
  if (config.backend == BackendKind::kReplay) {
    agent_options.duration_s = std::min(config.duration_s, RecordingDuration(config.replay_dir));
  }
  agent_options.settle_frames = config.planner.settle_frames;
  agent_options.stage_times = times;
  agent_options.roi = config.planner.roi;
  Agent agent(*backend, extractor, database, config.planner.tracker, *planner, agent_options);
  StopRule stop_rule(config.stop, config.planner.identify_threshold);
  RunRecorder recorder(dir, config, options.progress, stop_rule, times);
  if (options.keep_frames) {
    recorder.KeepFrames(std::make_unique<FrameKeeper>(dir.dir(), names, agent.tracker()));
  }
  if (times != nullptr) times->Add(setup_stage, StageTimes::Clock::now() - wall_start);
  RunEnd end = RunEnd::kDuration;
  std::exception_ptr fault;
  std::string fault_message;
  try {
    end = RunAgent(agent, recorder, stop_rule, backend->base(), &fault_message, stop);
  } catch (const std::exception& e) {
    // A robot that fails mid-run (the ER-1's link, a refused action after it) ends the run:
    // the run directory is finished with the frames so far and says why. In simulation or
    // on a recording an exception is a bug; its trial must not look finished to a sweep.
    if (backend->kind() != BackendKind::kHw) throw;
    end = RunEnd::kFault;
    fault = std::current_exception();
    fault_message = e.what();
  }
  if (options.progress) std::cerr << "\n";

  RunOutcome outcome;
  outcome.out_dir = dir.dir();
  {
    const ScopedStageTimer timer(times, "summary");
    outcome.summary = Summarize(config.model_set, config.true_model, recorder.frames(),
                                recorder.decisions(), config.planner.identify_threshold);
  }
  outcome.summary.planner = planner->name();
  outcome.summary.reinitializations = agent.tracker().num_reinitializations();
  outcome.summary.seed = config.seed;
  outcome.summary.interrupted = end == RunEnd::kInterrupted;
  outcome.summary.ended_by = ToString(end);
  if (stop_rule.met()) outcome.summary.held_model = names.at(stop_rule.held_model());
  outcome.summary.fault = fault_message;
  const auto wall_s = [&wall_start] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  };
  outcome.summary.wall_time_s = wall_s();
  if (options.profile) {
    profile.wall_s = outcome.summary.wall_time_s;
    outcome.summary.profile = profile;
  }
  dir.WriteSummary(outcome.summary);
  // No figures: the caller reports the fault.
  if (fault) std::rethrow_exception(fault);
  if (end == RunEnd::kFault) {
    throw std::runtime_error("the robot faulted during the run (" + dir.dir() +
                             " has the frames up to it): " + fault_message);
  }
  // A signal before the first frame leaves nothing to draw (the script fails on no frames).
  if (options.figures && !recorder.frames().empty()) {
    {
      const ScopedStageTimer timer(times, "figures");
      outcome.figures = DrawFigures("run", dir.dir());
    }
    if (options.profile) {  // the profile again, with the figures' time
      profile.wall_s = wall_s();
      outcome.summary.profile = profile;
      dir.WriteSummary(outcome.summary);
    }
  }
  return outcome;
}

}  // namespace nbv::experiments
