#include "apps/StagePipeline.h"

#include "core/AtomicFile.h"
#include "core/Error.h"
#include "core/Hash.h"
#include "core/Progress.h"

#include <fmt/format.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>

namespace fs = std::filesystem;

namespace navbench::app {

namespace {

using Clock = std::chrono::steady_clock;

std::string hex16(uint64_t v) { return fmt::format("{:016x}", v); }

fs::path manifestPath(const std::string& dir, const Stage& s) { return fs::path(dir) / "stages" / (s.name + ".json"); }

/// The manifest, or null when there is none; a corrupt one is an error
/// naming it (deleting it makes the stage run afresh).
nlohmann::json readManifest(const fs::path& path) {
  if (!fs::exists(path)) return nullptr;
  std::ifstream in(path);
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_discarded() || !j.is_object() || !j.contains("key") || !j.contains("state"))
    fail("'{}' is not a stage manifest (delete it to rerun the stage)", path.string());
  return j;
}

std::string utcNow() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

/// Holds DIR/.lock for the pipeline's life: two pipelines in one DIR would
/// run the same stage twice.
class DirLock {
 public:
  explicit DirLock(const fs::path& dir) {
    const fs::path path = dir / ".lock";
    fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) fail("cannot open '{}': {}", path.string(), std::strerror(errno));
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      ::close(fd_);
      fail("'{}' is in use by another pipeline (its lock '{}' is held)", dir.string(), path.string());
    }
  }
  ~DirLock() { ::close(fd_); }
  DirLock(const DirLock&) = delete;
  DirLock& operator=(const DirLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace

std::vector<std::string> stageKeys(const std::vector<Stage>& stages) {
  std::map<std::string, std::string> key_of;
  std::vector<std::string> keys;
  for (const Stage& s : stages) {
    if (s.name.empty() || s.name.find('/') != std::string::npos) fail("pipeline: bad stage name '{}'", s.name);
    if (key_of.count(s.name)) fail("pipeline: stage '{}' is listed twice", s.name);
    Fnv1a h;
    h.add(s.name).add(s.settings.dump());
    for (const std::string& a : s.command) h.add(a);
    h.add("inputs");
    for (const std::string& in : s.inputs) {
      const auto it = key_of.find(in);
      if (it == key_of.end()) fail("pipeline: stage '{}' reads '{}', which is not an earlier stage", s.name, in);
      h.add(in).add(it->second);
    }
    keys.push_back(hex16(h.value()));
    key_of[s.name] = keys.back();
  }
  return keys;
}

StageState stageState(const std::string& dir, const Stage& stage, const std::string& key) {
  const nlohmann::json m = readManifest(manifestPath(dir, stage));
  if (m.is_null() || m["key"] != key) return StageState::Fresh;
  return m["state"] == "done" ? StageState::Done : StageState::Resume;
}

int runLogged(const std::string& program, const std::vector<std::string>& args, const std::string& cwd,
              const std::string& log, const std::function<std::string()>& prefix) {
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) fail("pipe: {}", std::strerror(errno));
  std::vector<std::string> argv_s{program};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) {
    const int e = errno;
    ::close(fds[0]);
    ::close(fds[1]);
    fail("fork: {}", std::strerror(e));
  }
  if (pid == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);  // a killed pipeline leaves no stage running
    if (::getppid() != parent) ::_exit(127);
    ::dup2(fds[1], STDOUT_FILENO);
    ::dup2(fds[1], STDERR_FILENO);
    if (!cwd.empty() && ::chdir(cwd.c_str()) != 0) {
      const std::string msg = fmt::format("cannot enter '{}': {}\n", cwd, std::strerror(errno));
      [[maybe_unused]] auto w = ::write(STDERR_FILENO, msg.data(), msg.size());
      ::_exit(127);
    }
    ::execvp(program.c_str(), argv.data());
    const std::string msg = fmt::format("cannot run '{}': {}\n", program, std::strerror(errno));
    [[maybe_unused]] auto w = ::write(STDERR_FILENO, msg.data(), msg.size());
    ::_exit(127);
  }
  ::close(fds[1]);
  std::ofstream out(log, std::ios::app);
  std::string line;
  char buf[4096];
  const auto emit = [&] {
    out << line << '\n';
    out.flush();
    std::fprintf(stderr, "%s%s\n", prefix().c_str(), line.c_str());
    line.clear();
  };
  for (;;) {
    const ssize_t n = ::read(fds[0], buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    for (ssize_t i = 0; i < n; ++i) {
      if (buf[i] == '\n' || buf[i] == '\r') {
        if (!line.empty()) emit();
      } else {
        line += buf[i];
      }
    }
  }
  if (!line.empty()) emit();
  ::close(fds[0]);
  int status = 0;
  for (;;) {
    if (::waitpid(pid, &status, 0) == pid) break;
    if (errno != EINTR) fail("waiting for '{}': {}", program, std::strerror(errno));  // never taken for done
  }
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 1;
}

namespace {

/// One sitting of a pipeline: the stages' keys and states, pipeline.json,
/// and the estimate's scale (reference seconds x how this machine did on
/// the stages it has finished; x 1 before any).
class Sitting {
 public:
  Sitting(const std::vector<Stage>& stages, const PipelineOptions& o)
      : stages_(stages), o_(o), dir_(o.dir), keys_(stageKeys(stages)) {
    for (const Stage& s : stages_) {
      const fs::path rel =
          fs::absolute(s.output).lexically_normal().lexically_relative(fs::absolute(dir_).lexically_normal());
      if (s.output.empty() || rel.empty() || rel == "." || *rel.begin() == "..")
        fail("pipeline: stage '{}' writes '{}', which is not inside '{}'", s.name, s.output, o.dir);
    }
    readStates();
  }

  void readStates() {
    states_.clear();
    done_est_ = done_wall_ = 0;
    for (size_t i = 0; i < stages_.size(); ++i) {
      states_.push_back(stageState(o_.dir, stages_[i], keys_[i]));
      if (states_[i] != StageState::Done) continue;
      done_est_ += stages_[i].estimate_s;
      done_wall_ += readManifest(manifestPath(o_.dir, stages_[i])).value("wall_s", 0.0);
    }
  }

  void printPlan() const {
    double todo = 0;
    size_t to_run = 0;
    for (size_t i = 0; i < stages_.size(); ++i)
      if (states_[i] != StageState::Done) {
        todo += stages_[i].estimate_s;
        ++to_run;
      }
    std::fprintf(stderr, "%s: %zu stages, %zu to run, about %s (reference 2-core times x %.2f)\n", o_.label.c_str(),
                 stages_.size(), to_run, shortDuration(todo * factor()).c_str(), factor());
    for (size_t i = 0; i < stages_.size(); ++i) {
      const Stage& s = stages_[i];
      const bool had_output = states_[i] == StageState::Fresh && fs::exists(s.output);
      const char* what = states_[i] == StageState::Done                               ? "done"
                         : states_[i] == StageState::Resume && !s.restart_when_killed ? "resume"
                         : had_output                                                 ? "redo"
                                                                                      : "run";
      std::fprintf(stderr, "  %2zu. %-22s %-7s %9s  %s\n", i + 1, s.name.c_str(), what,
                   states_[i] == StageState::Done ? "" : shortDuration(s.estimate_s * factor()).c_str(),
                   (s.summary + (s.shards && !o_.launcher.empty() ? " [over ranks]" : "")).c_str());
    }
    std::fflush(stderr);
  }

  /// Runs what is not done, under DIR's lock.
  void run() {
    fs::create_directories(dir_ / "stages");
    fs::create_directories(dir_ / "logs");
    const DirLock lock(dir_);
    readStates();  // again under the lock: another pipeline may have finished stages
    readRecord();
    writeRecord();
    double remaining = 0;
    for (size_t i = 0; i < stages_.size(); ++i)
      if (states_[i] != StageState::Done) remaining += stages_[i].estimate_s;
    for (size_t i = 0; i < stages_.size(); ++i) {
      if (states_[i] == StageState::Done) continue;
      remaining -= stages_[i].estimate_s;
      runStage(i, remaining);
    }
    record_["sittings"].back()["finished"] = utcNow();
    writeRecord();
  }

 private:
  double factor() const { return done_est_ > 60 ? std::clamp(done_wall_ / done_est_, 0.2, 5.0) : 1.0; }

  /// pipeline.json: what every stage ran on and how long it took, across
  /// sittings (wall times add up over attempts).
  void readRecord() {
    const fs::path path = dir_ / "pipeline.json";
    if (fs::exists(path)) {
      std::ifstream in(path);
      record_ = nlohmann::json::parse(in, nullptr, false);
    }
    if (record_.is_discarded() || !record_.is_object()) record_ = nlohmann::json::object();
    if (!record_["sittings"].is_array()) record_["sittings"] = nlohmann::json::array();
    record_["sittings"].push_back({{"started", utcNow()}, {"provenance", o_.provenance}});
  }

  nlohmann::json stageRecord(size_t i) const {
    const Stage& s = stages_[i];
    nlohmann::json ins = nlohmann::json::object();
    for (const std::string& in : s.inputs)
      for (size_t k = 0; k < i; ++k)
        if (stages_[k].name == in) ins[in] = keys_[k];
    const nlohmann::json m = readManifest(manifestPath(o_.dir, s));
    return {{"name", s.name},
            {"key", keys_[i]},
            {"state", m.is_null() ? "pending" : m["state"]},
            {"inputs", ins},
            {"settings", s.settings},
            {"command", s.command},
            {"output", s.output},
            {"estimate_s", s.estimate_s},
            {"attempts", m.is_null() ? 0 : m.value("attempts", 0)},
            {"wall_s", m.is_null() ? 0.0 : m.value("wall_s", 0.0)}};
  }

  void writeRecord() {
    nlohmann::json list = nlohmann::json::array();
    double total = 0;
    for (size_t i = 0; i < stages_.size(); ++i) {
      list.push_back(stageRecord(i));
      total += list.back()["wall_s"].get<double>();
    }
    record_["stages"] = list;
    record_["wall_s"] = total;
    writeFileAtomic((dir_ / "pipeline.json").string(), record_.dump(2) + "\n");
  }

  /// The program and arguments of stage `s`: its command, the resume
  /// arguments when it continues, under the launcher when it shards.
  std::pair<std::string, std::vector<std::string>> commandOf(const Stage& s, bool resume) const {
    std::vector<std::string> args = s.command;
    args.insert(args.end(), s.runtime_args.begin(), s.runtime_args.end());
    if (resume) args.insert(args.end(), s.resume_args.begin(), s.resume_args.end());
    if (!s.shards || o_.launcher.empty()) return {o_.program, args};
    args.insert(args.begin(), o_.program);
    args.insert(args.begin(), o_.launcher.begin() + 1, o_.launcher.end());
    args.push_back("--mpi");
    return {o_.launcher.front(), args};
  }

  void runStage(size_t i, double remaining) {
    const Stage& s = stages_[i];
    const fs::path mpath = manifestPath(o_.dir, s);
    nlohmann::json m = readManifest(mpath);
    const bool resume = states_[i] == StageState::Resume && !s.restart_when_killed;
    if (!resume) {
      std::error_code ec;
      fs::remove_all(s.output, ec);
      if (ec) fail("stage {}: cannot remove its old output '{}': {}", s.name, s.output, ec.message());
      m = {{"stage", s.name}, {"key", keys_[i]}, {"attempts", 0}, {"wall_s", 0.0}};
    }
    m["state"] = "running";
    m["attempts"] = m.value("attempts", 0) + 1;
    m["command"] = s.command;
    m["started"] = utcNow();
    writeFileAtomic(mpath.string(), m.dump(2) + "\n");

    const auto t0 = Clock::now();
    const auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - t0).count(); };
    const auto [program, args] = commandOf(s, resume);
    std::fprintf(stderr, "%s: [%zu/%zu] %s%s: %s\n", o_.label.c_str(), i + 1, stages_.size(), s.name.c_str(),
                 resume ? " (resumed)" : "", s.summary.c_str());
    if (s.before) s.before();
    const std::string log = (dir_ / "logs" / (s.name + ".log")).string();
    const std::string tag = fmt::format("[{}/{} {}", i + 1, stages_.size(), s.name);
    const int code = runLogged(program, args, o_.dir, log, [&] {
      const double eta = std::max(0.0, s.estimate_s * factor() - elapsed()) + remaining * factor();
      return fmt::format("{} {}, pipeline ETA {}] ", tag, shortDuration(elapsed()), shortDuration(eta));
    });
    const double wall = elapsed();
    m["wall_s"] = m.value("wall_s", 0.0) + wall;
    if (code != 0) {
      writeFileAtomic(mpath.string(), m.dump(2) + "\n");
      writeRecord();
      fail("stage {} failed (exit {}); its output is in '{}'. Rerun with --resume to {}", s.name, code, log,
           s.restart_when_killed ? "run it again (it starts over)" : "continue it");
    }
    m["state"] = "done";
    m["finished"] = utcNow();
    writeFileAtomic(mpath.string(), m.dump(2) + "\n");
    done_est_ += s.estimate_s;
    done_wall_ += wall;
    writeRecord();
    std::fprintf(stderr, "%s: [%zu/%zu] %s done in %s\n", o_.label.c_str(), i + 1, stages_.size(), s.name.c_str(),
                 shortDuration(wall).c_str());
  }

  const std::vector<Stage>& stages_;
  const PipelineOptions& o_;
  const fs::path dir_;
  const std::vector<std::string> keys_;
  std::vector<StageState> states_;
  double done_est_ = 0, done_wall_ = 0;
  nlohmann::json record_ = nlohmann::json::object();
};

}  // namespace

void runPipeline(const std::vector<Stage>& stages, const PipelineOptions& o) {
  Sitting sitting(stages, o);
  sitting.printPlan();
  if (!o.plan_only) sitting.run();
}

}  // namespace navbench::app
