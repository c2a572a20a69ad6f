#include "nbv/experiments/slurm_sweep.h"

#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "nbv/experiments/experiment_runner.h"

namespace nbv::experiments {
namespace fs = std::filesystem;

std::string ShellQuote(const std::string& text) {
  static const std::string kSafe =
      "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_@%+=:,./-";
  if (!text.empty() && text.find_first_not_of(kSafe) == std::string::npos) return text;
  std::string out = "'";
  for (char c : text) {
    if (c == '\'') out += "'\\''";
    else out += c;
  }
  return out + "'";
}

namespace {

// A value that goes on an #SBATCH line as it is: sbatch splits those lines at whitespace,
// and a '%' in a file name is one of its patterns.
void CheckSbatchWord(const std::string& what, const std::string& value, bool allow_percent) {
  for (char c : value) {
    if (std::isspace(static_cast<unsigned char>(c)) || c == '"' || c == '\'' ||
        (!allow_percent && c == '%')) {
      throw std::invalid_argument(what + " '" + value + "': an #SBATCH line cannot hold " +
                                  (c == '%' ? std::string("'%'") : "quotes or whitespace"));
    }
  }
}

void CheckAbsolute(const std::string& what, const std::string& path) {
  if (path.empty() || !fs::path(path).is_absolute()) {
    throw std::invalid_argument("slurm: " + what + " '" + path +
                                "' must be an absolute path (the compute nodes run the scripts)");
  }
}

std::string Join(const std::vector<std::string>& words) {
  std::string out;
  // (Appends, not "literal" + std::string: g++ 12 warns falsely on that at -O3.)
  for (const std::string& w : words) {
    if (!out.empty()) out += ' ';
    out += ShellQuote(w);
  }
  return out;
}

// --trials, --set and --keep-frames: the words every command of the sweep shares.
void AddPlanArgs(const SlurmSweepOptions& o, std::vector<std::string>* args) {
  args->insert(args->end(), {"--out", o.out_dir, "--trials", std::to_string(o.trials_per_model)});
  for (const std::string& s : o.overrides) args->insert(args->end(), {"--set", s});
}

std::string SbatchHeader(const SlurmSweepOptions& o, const std::string& job_name,
                         const std::string& output, int cpus) {
  std::ostringstream s;
  s << "#!/bin/bash\n"
    << "#SBATCH --job-name=" << job_name << "\n"
    << "#SBATCH --output=" << output << "\n"
    << "#SBATCH --chdir=" << o.out_dir << "\n"
    << "#SBATCH --ntasks=1\n"
    << "#SBATCH --cpus-per-task=" << cpus << "\n";
  if (!o.partition.empty()) s << "#SBATCH --partition=" << o.partition << "\n";
  if (!o.time_limit.empty()) s << "#SBATCH --time=" << o.time_limit << "\n";
  for (const std::string& a : o.sbatch_args) s << "#SBATCH " << a << "\n";
  return s.str();
}

fs::path SlurmDir(const std::string& out_dir) { return fs::path(out_dir) / "slurm"; }

std::string ReadText(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// out_dir/slurm/plan.txt: the overrides and the trial ids the sweep's jobs run.
std::string PlanText(const std::vector<std::string>& overrides, const std::vector<TrialSpec>& plan) {
  std::ostringstream s;
  s << "# nbv sweep --slurm: what this folder's jobs run; --collect and a resubmission check it\n";
  for (const std::string& o : overrides) s << "set " << o << "\n";
  for (const TrialSpec& t : plan) s << "trial " << t.id() << "\n";
  return s.str();
}

std::vector<std::string> Lines(const std::string& text, const std::string& prefix) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(prefix, 0) == 0) out.push_back(line.substr(prefix.size()));
  }
  return out;
}

std::string FindOnPath(const std::string& name) {
  if (name.find('/') != std::string::npos) return access(name.c_str(), X_OK) == 0 ? name : "";
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path ? path : "/usr/bin:/bin");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    const fs::path candidate = fs::path(dir.empty() ? "." : dir) / name;
    if (access(candidate.c_str(), X_OK) == 0 && !fs::is_directory(candidate)) {
      return candidate.string();
    }
  }
  return "";
}

std::string Trim(std::string s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.pop_back();
  size_t b = 0;
  while (b < s.size() && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  return s.substr(b);
}

// The jobs out_dir/slurm/jobs.txt lists ("array 123", "collect 124"), oldest first.
std::vector<std::string> RecordedJobs(const std::string& out_dir) {
  std::vector<std::string> ids;
  for (const std::string& line : Lines(ReadText(SlurmDir(out_dir) / "jobs.txt"), "")) {
    const auto space = line.find(' ');
    if (space != std::string::npos) ids.push_back(Trim(line.substr(space + 1)));
  }
  return ids;
}

}  // namespace

void ValidateSlurmSweepOptions(const SlurmSweepOptions& o) {
  CheckAbsolute("the nbv executable", o.nbv_executable);
  CheckAbsolute("the config", o.config_path);
  CheckAbsolute("the sweep folder", o.out_dir);
  CheckSbatchWord("the sweep folder", o.out_dir, false);
  if (o.trials_per_model < 1) throw std::invalid_argument("slurm: --trials must be >= 1");
  if (o.array_size < 1) {
    throw std::invalid_argument("--array-size " + std::to_string(o.array_size) + " must be >= 1");
  }
  if (o.jobs_per_task < 1) throw std::invalid_argument("slurm: --jobs must be >= 1");
  if (o.job_name.empty()) throw std::invalid_argument("slurm: the job name is empty");
  CheckSbatchWord("--partition", o.partition, false);
  CheckSbatchWord("--time", o.time_limit, false);
  CheckSbatchWord("the job name", o.job_name, false);
  for (const std::string& a : o.sbatch_args) {
    if (a.rfind("-", 0) != 0) {
      throw std::invalid_argument("--sbatch-arg '" + a + "': expected an sbatch option, e.g. "
                                  "--account=NAME");
    }
    CheckSbatchWord("--sbatch-arg", a, true);
  }
}

std::string SlurmArrayScript(const SlurmSweepOptions& o, const std::string& array_spec) {
  ValidateSlurmSweepOptions(o);
  if (array_spec.empty()) throw std::invalid_argument("slurm: no array tasks to submit");
  const std::string n = std::to_string(o.array_size);
  std::ostringstream s;
  s << SbatchHeader(o, o.job_name, (SlurmDir(o.out_dir) / "%A_%a.out").string(), o.jobs_per_task)
    << "#SBATCH --array=" << array_spec << "\n"
    << "#\n"
    << "# Written by `nbv sweep --slurm`: array task K of " << n << " runs shard K/" << n
    << " of the sweep in\n# " << o.out_dir << "\n"
    << "# (trial i belongs to shard K when i % " << n << " == K - 1). A trial whose\n"
    << "# trials/<id>/summary.json exists is skipped, so resubmitting reruns only the\n"
    << "# unfinished ones. The sweep folder, the nbv executable, the config and the model\n"
    << "# database are named by absolute path: they must be on a filesystem every node sees.\n"
    << "# The database was trained (or checked) before submitting; --no-train makes a task\n"
    << "# fail rather than train it again.\n"
    << "# Merge the shards when the array has ended:\n#   " << CollectCommand(o) << "\n"
    << "set -eu\n"
    << "shard=\"${SLURM_ARRAY_TASK_ID:?submit this script with sbatch: it is a job array}/"
    << n << "\"\n";
  std::vector<std::string> args = {o.nbv_executable, "sweep", o.config_path};
  std::vector<std::string> tail = {"--jobs", std::to_string(o.jobs_per_task), "--no-summary",
                                   "--no-train", "--no-figures"};
  if (o.keep_frames) tail.push_back("--keep-frames");
  AddPlanArgs(o, &args);
  args.insert(args.end(), tail.begin(), tail.end());
  s << "exec " << Join({args[0], args[1], args[2]}) << " --shard \"$shard\" "
    << Join(std::vector<std::string>(args.begin() + 3, args.end())) << "\n";
  return s.str();
}

std::string CollectCommand(const SlurmSweepOptions& o) {
  std::vector<std::string> args = {o.nbv_executable, "sweep", o.config_path, "--collect"};
  AddPlanArgs(o, &args);
  if (!o.figures) args.push_back("--no-figures");
  return Join(args);
}

std::string SubmitCommand(const SlurmSweepOptions& o, bool dependent_collect) {
  std::vector<std::string> args = {o.nbv_executable, "sweep", o.config_path, "--slurm"};
  AddPlanArgs(o, &args);
  args.insert(args.end(), {"--array-size", std::to_string(o.array_size)});
  if (o.jobs_per_task != 1) args.insert(args.end(), {"--jobs", std::to_string(o.jobs_per_task)});
  if (!o.partition.empty()) args.insert(args.end(), {"--partition", o.partition});
  if (!o.time_limit.empty()) args.insert(args.end(), {"--time", o.time_limit});
  if (o.job_name != "nbv-sweep") args.insert(args.end(), {"--job-name", o.job_name});
  for (const std::string& a : o.sbatch_args) args.push_back("--sbatch-arg=" + a);
  if (o.keep_frames) args.push_back("--keep-frames");
  if (!o.figures) args.push_back("--no-figures");
  if (dependent_collect) args.push_back("--dependent-collect");
  return Join(args);
}

std::string SlurmCollectScript(const SlurmSweepOptions& o, const std::string& array_job_id) {
  ValidateSlurmSweepOptions(o);
  CheckSbatchWord("the array job id", array_job_id, false);
  if (array_job_id.empty()) throw std::invalid_argument("slurm: the collect job needs a job id");
  std::ostringstream s;
  s << SbatchHeader(o, o.job_name + "-collect", (SlurmDir(o.out_dir) / "collect_%j.out").string(), 1)
    << "#SBATCH --dependency=afterany:" << array_job_id << "\n"
    << "#\n"
    << "# Written by `nbv sweep --slurm --dependent-collect`: after array job " << array_job_id
    << "\n# has ended, however its tasks ended, merges the shards' trials into summary.csv,\n"
    << "# summary.md and Fig. 4, and fails naming the trials that are missing.\n"
    << "set -eu\n"
    << "exec " << CollectCommand(o) << "\n";
  return s.str();
}

std::string ArraySpec(const std::vector<int>& task_ids) {
  std::vector<int> ids = task_ids;
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  std::string out;
  for (size_t i = 0; i < ids.size();) {
    size_t j = i;
    while (j + 1 < ids.size() && ids[j + 1] == ids[j] + 1) ++j;
    if (!out.empty()) out += ',';
    out += std::to_string(ids[i]);
    if (j > i) {
      out += '-';
      out += std::to_string(ids[j]);
    }
    i = j + 1;
  }
  return out;
}

SweepProgress CheckSweepProgress(const std::string& out_dir, const std::vector<TrialSpec>& plan) {
  const fs::path trials = fs::path(out_dir) / "trials";
  SweepProgress p;
  for (const TrialSpec& t : plan) {
    if (fs::exists(trials / t.id() / "summary.json")) p.finished.push_back(t.id());
    else if (fs::exists(trials / (t.id() + ".log"))) p.failed.push_back(t.id());
    else p.not_run.push_back(t.id());
  }
  return p;
}

std::vector<int> UnfinishedShards(const std::string& out_dir, const std::vector<TrialSpec>& plan,
                                  int shard_count) {
  if (shard_count < 1) throw std::invalid_argument("slurm: the shard count must be >= 1");
  const fs::path trials = fs::path(out_dir) / "trials";
  std::set<int> shards;
  for (const TrialSpec& t : plan) {
    if (!fs::exists(trials / t.id() / "summary.json")) shards.insert(t.index % shard_count + 1);
  }
  return {shards.begin(), shards.end()};
}

ProcessResult RunProgram(const std::vector<std::string>& argv, const std::string& what_for) {
  if (argv.empty()) throw std::invalid_argument("RunProgram: no program");
  const std::string program = FindOnPath(argv[0]);
  if (program.empty()) {
    throw std::runtime_error("'" + argv[0] + "' not found on PATH: " + what_for);
  }
  int out_pipe[2], err_pipe[2];
  if (pipe(out_pipe) != 0 || pipe(err_pipe) != 0) {
    throw std::runtime_error("cannot run " + argv[0] + ": pipe: " + std::strerror(errno));
  }
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("cannot run " + argv[0] + ": fork: " + std::strerror(errno));
  if (pid == 0) {
    dup2(out_pipe[1], STDOUT_FILENO);
    dup2(err_pipe[1], STDERR_FILENO);
    for (int fd : {out_pipe[0], out_pipe[1], err_pipe[0], err_pipe[1]}) close(fd);
    std::vector<std::string> args = argv;
    std::vector<char*> cargs;
    for (std::string& a : args) cargs.push_back(a.data());
    cargs.push_back(nullptr);
    execv(program.c_str(), cargs.data());
    std::fprintf(stderr, "exec %s: %s\n", program.c_str(), std::strerror(errno));
    _exit(127);
  }
  close(out_pipe[1]);
  close(err_pipe[1]);
  ProcessResult r;
  pollfd fds[2] = {{out_pipe[0], POLLIN, 0}, {err_pipe[0], POLLIN, 0}};
  std::string* sinks[2] = {&r.out, &r.err};
  int open_fds = 2;
  char buffer[4096];
  while (open_fds > 0) {
    if (poll(fds, 2, -1) < 0) {
      if (errno == EINTR) continue;
      break;
    }
    for (int i = 0; i < 2; ++i) {
      if (fds[i].fd < 0 || !(fds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      const ssize_t n = read(fds[i].fd, buffer, sizeof(buffer));
      if (n > 0) {
        sinks[i]->append(buffer, static_cast<size_t>(n));
      } else if (n == 0 || errno != EINTR) {
        close(fds[i].fd);
        fds[i].fd = -1;
        --open_fds;
      }
    }
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return r;
}

std::string SubmitBatchScript(const std::string& script_path) {
  const std::vector<std::string> argv = {"sbatch", "--parsable", script_path};
  const ProcessResult r = RunProgram(
      argv, "--slurm submits with Slurm's sbatch (Debian: slurm-client); run it on a host of "
            "the cluster");
  // --parsable prints "<job id>" or "<job id>;<cluster>".
  const std::string id = Trim(r.out.substr(0, r.out.find(';')));
  if (r.exit_code != 0 || id.empty() || id.find_first_not_of("0123456789") != std::string::npos) {
    throw std::runtime_error("slurm: `" + Join(argv) + "` failed (exit " +
                             std::to_string(r.exit_code) + "): " +
                             (Trim(r.err).empty() ? "printed no job id: " + Trim(r.out)
                                                  : Trim(r.err)));
  }
  return id;
}

bool JobInQueue(const std::string& job_id) {
  const std::vector<std::string> argv = {"squeue", "--noheader", "--jobs", job_id, "--format=%i"};
  const ProcessResult r = RunProgram(argv, "Slurm's squeue (Debian: slurm-client)");
  if (r.exit_code == 0) return !Trim(r.out).empty();
  // A job that has left the controller's memory (MinJobAge) is not queued any more.
  if (r.err.find("Invalid job id") != std::string::npos) return false;
  throw std::runtime_error("slurm: `" + Join(argv) + "` failed (exit " +
                           std::to_string(r.exit_code) + "): " + Trim(r.err));
}

void WaitForJobs(const std::vector<std::string>& job_ids, double max_poll_s) {
  double poll_s = 1.0;
  std::string last;
  while (true) {
    std::string queued;
    for (const std::string& id : job_ids) {
      if (!JobInQueue(id)) continue;
      if (!queued.empty()) queued += ' ';
      queued += id;
    }
    if (queued.empty()) return;
    if (queued != last) std::cerr << "slurm: waiting for job(s) " << queued << "\n";
    last = queued;
    std::this_thread::sleep_for(std::chrono::duration<double>(poll_s));
    poll_s = std::min(max_poll_s, poll_s * 1.5);
  }
}

SlurmSubmission SubmitSlurmSweep(const SlurmSweepOptions& o, const std::vector<TrialSpec>& plan,
                                 bool dependent_collect) {
  ValidateSlurmSweepOptions(o);
  if (plan.empty()) throw std::invalid_argument("slurm: the sweep has no trials");
  const fs::path slurm = SlurmDir(o.out_dir);
  fs::create_directories(slurm);
  fs::create_directories(fs::path(o.out_dir) / "trials");

  // Another plan in the same folder would mix two sweeps' trials.
  const fs::path plan_file = slurm / "plan.txt";
  const std::string plan_text = PlanText(o.overrides, plan);
  if (fs::exists(plan_file) && ReadText(plan_file) != plan_text) {
    throw std::runtime_error(
        "slurm: " + o.out_dir + " holds a sweep submitted with other trials or --set (" +
        plan_file.string() + "); resubmit with the same --trials and --set, or use another --out");
  }
  // Tasks of an earlier submission still running would run the same trials at once.
  for (const std::string& id : RecordedJobs(o.out_dir)) {
    if (JobInQueue(id)) {
      throw std::runtime_error("slurm: job " + id + " of this sweep is still in the queue "
                               "(squeue -j " + id + "); wait for it to end or scancel " + id +
                               ", then resubmit");
    }
  }
  std::ofstream(plan_file) << plan_text;
  std::ofstream(slurm / "command.txt") << SubmitCommand(o, dependent_collect) << "\n";

  SlurmSubmission s;
  s.trials = static_cast<int>(plan.size());
  s.finished_before = static_cast<int>(CheckSweepProgress(o.out_dir, plan).finished.size());
  s.tasks = UnfinishedShards(o.out_dir, plan, o.array_size);
  if (s.tasks.empty()) return s;
  s.array_script = (slurm / "array.sh").string();
  std::ofstream(s.array_script) << SlurmArrayScript(o, ArraySpec(s.tasks));
  s.array_job_id = SubmitBatchScript(s.array_script);
  std::ofstream(slurm / "jobs.txt", std::ios::app) << "array " << s.array_job_id << "\n";
  if (dependent_collect) {
    const fs::path collect = slurm / "collect.sh";
    std::ofstream(collect) << SlurmCollectScript(o, s.array_job_id);
    s.collect_job_id = SubmitBatchScript(collect.string());
    std::ofstream(slurm / "jobs.txt", std::ios::app) << "collect " << s.collect_job_id << "\n";
  }
  return s;
}

CollectResult CollectSweep(const std::string& out_dir, const std::vector<TrialSpec>& plan,
                           bool figures, const std::string& resubmit_hint) {
  const fs::path plan_file = SlurmDir(out_dir) / "plan.txt";
  if (fs::exists(plan_file)) {
    std::vector<std::string> ids;
    for (const TrialSpec& t : plan) ids.push_back(t.id());
    const std::vector<std::string> recorded = Lines(ReadText(plan_file), "trial ");
    if (recorded != ids) {
      throw std::runtime_error("collect: " + out_dir + " was submitted with " +
                               std::to_string(recorded.size()) + " trials (" +
                               plan_file.string() + "), this command plans " +
                               std::to_string(ids.size()) + "; pass the same --trials and --set");
    }
  }
  CollectResult r;
  r.progress = CheckSweepProgress(out_dir, plan);
  std::ostringstream report;
  report << WriteSweepSummary(out_dir);
  if (figures && !r.progress.finished.empty()) r.figures = DrawFigures("sweep", out_dir);
  report << "\nnbv sweep --collect: " << r.progress.finished.size() << " of " << plan.size()
         << " trials finished\n"
         << "  summary: " << (fs::path(out_dir) / "summary.csv").string() << ", "
         << (fs::path(out_dir) / "summary.md").string() << "\n";
  for (const std::string& f : r.figures) report << "  figure:  " << f << "\n";
  const fs::path trials = fs::path(out_dir) / "trials";
  if (!r.progress.failed.empty()) {
    report << "  " << r.progress.failed.size()
           << " failed (or were killed, or still run); their logs:\n";
    for (const std::string& id : r.progress.failed) {
      report << "    " << (trials / (id + ".log")).string() << "\n";
    }
  }
  if (!r.progress.not_run.empty()) {
    report << "  " << r.progress.not_run.size() << " never started (their array task "
           << "failed first or has not run; task logs: "
           << (SlurmDir(out_dir) / "<job>_<task>.out").string() << "):\n";
    for (const std::string& id : r.progress.not_run) report << "    " << id << "\n";
  }
  for (const std::string& id : RecordedJobs(out_dir)) {
    // A collect job is itself in the queue while it runs; only the others matter.
    const char* self = std::getenv("SLURM_JOB_ID");
    if (self != nullptr && id == self) continue;
    try {
      if (JobInQueue(id)) report << "  job " << id << " is still in the queue: wait for it\n";
    } catch (const std::exception&) {
      // No squeue here (collecting on another host): nothing to add.
    }
  }
  // The submission's own command line, when the sweep was submitted to Slurm.
  std::string hint = Trim(ReadText(SlurmDir(out_dir) / "command.txt"));
  if (hint.empty()) hint = resubmit_hint;
  if (r.progress.unfinished() > 0 && !hint.empty()) {
    report << "  rerun the unfinished trials (finished ones are kept):\n    " << hint << "\n";
  }
  r.report = report.str();
  return r;
}

}  // namespace nbv::experiments
