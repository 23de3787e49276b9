// The evaluator end to end on the quick preset (3 test homes, generated once
// by the eval_quick_data CTest fixture): baselines' figures, determinism over
// thread counts, kill + resume, bad input. Renders are small (the protocol's
// 640x480 is a knob) to keep each test well under a minute on 2 cores.
#include "agents/AgentRegistry.h"
#include "eval/EvalRun.h"
#include "eval/Evaluator.h"
#include "core/Progress.h"
#include "metrics/RunLog.h"
#include "metrics/Spl.h"
#include "core/Error.h"

#include "eval/EvalTestData.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

using namespace navbench;
namespace fs = std::filesystem;

namespace {

const fs::path kData = navbench::testing::kEvalData;
const fs::path kScenes = navbench::testing::kEvalScenes;

fs::path episodesDir() { return navbench::testing::evalEpisodesDir(); }
fs::path freshDir(const std::string& name) { return navbench::testing::freshTestDir("eval_test", name); }

std::string readFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

size_t lineCount(const fs::path& p) {
  const std::string s = readFile(p);
  return static_cast<size_t>(std::count(s.begin(), s.end(), '\n'));
}

eval::EvalRunOptions baseOptions(const std::string& agent, const fs::path& out) {
  eval::EvalRunOptions o;
  o.agent = agent;
  o.episodes_dir = episodesDir().string();
  o.scenes_dir = kScenes.string();
  o.out = out.string();
  o.threads = 2;
  o.width = 32;
  o.height = 24;
  o.progress = navbench::Progress::Style::Quiet;
  o.fsync_each = false;
  return o;
}

/// Records sorted by key, wall time zeroed (the one field allowed to differ).
std::vector<metrics::EpisodeResult> canonical(std::vector<metrics::EpisodeResult> rs) {
  for (auto& r : rs) r.wall_seconds = 0.0;
  std::sort(rs.begin(), rs.end(), [](const auto& a, const auto& b) { return a.key() < b.key(); });
  return rs;
}

void expectSameRecords(const std::vector<metrics::EpisodeResult>& a, const std::vector<metrics::EpisodeResult>& b) {
  const auto ca = canonical(a), cb = canonical(b);
  ASSERT_EQ(ca.size(), cb.size());
  for (size_t i = 0; i < ca.size(); ++i) {
    EXPECT_TRUE(metrics::sameRecord(ca[i], cb[i])) << metrics::toJsonLine(ca[i]) << "\nvs\n"
                                                    << metrics::toJsonLine(cb[i]);
  }
}

struct CliResult {
  int status = -1;  // exit code, or 128 + signal
  std::string err;
};

/// Starts the CLI with stdout/stderr to files; returns its pid.
pid_t spawnCli(const std::vector<std::string>& args, const fs::path& errFile) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int err = ::open(errFile.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int out = ::open("/dev/null", O_WRONLY);
    ::dup2(out, 1);
    ::dup2(err, 2);
    std::vector<char*> argv;
    std::string cli = NAVBENCH_CLI;
    argv.push_back(cli.data());
    std::vector<std::string> copy = args;
    for (auto& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(cli.c_str(), argv.data());
    ::_exit(127);
  }
  return pid;
}

CliResult waitCli(pid_t pid, const fs::path& errFile) {
  int st = 0;
  ::waitpid(pid, &st, 0);
  CliResult r;
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
  r.err = readFile(errFile);
  return r;
}

CliResult runCli(const std::vector<std::string>& args) {
  const fs::path errFile = freshDir("stderr_" + std::to_string(std::rand())).string() + ".txt";
  return waitCli(spawnCli(args, errFile), errFile);
}

std::vector<std::string> evalArgs(const std::string& agent, const fs::path& out, const std::string& limit) {
  return {"eval", "--agent", agent, "--episodes", episodesDir().string(), "--scenes", kScenes.string(),
          "--out", out.string(), "--threads", "1", "--limit", limit, "--width", "32", "--height", "24",
          "--progress", "log"};
}

/// Removes this process's temporary run directories at exit.
class TempCleanup : public ::testing::Environment {
 public:
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(fs::temp_directory_path() / ("navbench_eval_test_" + std::to_string(::getpid())), ec);
  }
};
const auto* const kCleanup = ::testing::AddGlobalTestEnvironment(new TempCleanup);

}  // namespace

TEST(EvalQuick, OracleIsTheUpperBound) {
  const fs::path out = freshDir("oracle");
  const eval::EvalRunOutcome r = eval::runEvalToDirectory(baseOptions("oracle", out));
  int counted = 0, successes = 0;
  double spl = 0.0;
  for (const auto& rec : r.records) {
    ASSERT_TRUE(rec.countsInMetrics()) << rec.message;
    ++counted;
    successes += rec.success;
    spl += rec.spl;
    if (rec.success) {
      EXPECT_TRUE(rec.stop_called);
      EXPECT_LE(rec.final_distance_to_goal, metrics::kSuccessRadius);
      EXPECT_LE(rec.steps, 500);
      // Triangle inequality of walking distances: start -> stop -> goal is no
      // shorter than start -> goal (5 cm for the geodesic's snapping).
      EXPECT_GE(rec.path_length + rec.final_geodesic_to_goal, rec.length_shortest - 0.05)
          << rec.episode_id;
      // It was within the radius by its last step, no farther than where it stopped.
      EXPECT_GE(rec.first_step_within_success, 0) << rec.episode_id;
      EXPECT_LT(rec.first_step_within_success, rec.steps) << rec.episode_id;
      EXPECT_LE(rec.min_distance_to_goal, rec.final_distance_to_goal) << rec.episode_id;
    }
  }
  ASSERT_GE(counted, 30);  // quick: 10 per split (generator may fall short on 3 homes)
  EXPECT_GE(static_cast<double>(successes) / counted, 0.95) << successes << "/" << counted;
  EXPECT_GE(spl / counted, 0.85);
  for (const char* f : {"config.yaml", "provenance.json", "episodes.jsonl", "summary.json", "table.md", "table.csv",
                        "table.tex"}) {
    EXPECT_TRUE(fs::exists(out / f)) << f;
  }
  EXPECT_EQ(lineCount(out / "episodes.jsonl"), r.records.size());
  const auto prov = nlohmann::json::parse(readFile(out / "provenance.json"));
  EXPECT_TRUE(prov.contains("git_revision"));
  EXPECT_TRUE(prov.contains("cpu_model"));
  EXPECT_TRUE(prov["command_line"].is_array());
  EXPECT_FALSE(prov["libraries"]["opencv"].get<std::string>().empty());
}

TEST(EvalQuick, RandomRarelySucceeds) {
  const fs::path out = freshDir("random");
  const eval::EvalRunOutcome r = eval::runEvalToDirectory(baseOptions("random", out));
  ASSERT_GE(r.records.size(), 30u);
  int successes = 0;
  for (const auto& rec : r.records) {
    successes += rec.success;
    EXPECT_FALSE(rec.stop_called);  // random never stops ...
    EXPECT_EQ(rec.steps, 500);      // ... so it always uses the whole budget
    EXPECT_EQ(rec.termination, metrics::Termination::Timeout);
    EXPECT_GT(rec.path_length, 0.0);
    EXPECT_LE(rec.path_length, 500 * 0.25 + 1e-3);
  }
  EXPECT_LE(static_cast<double>(successes) / r.records.size(), 0.10);
  EXPECT_EQ(r.stats.steps, static_cast<long long>(500 * r.records.size()));
}

TEST(EvalQuick, MaxStepsEndsEpisodesAndIsPartOfTheRun) {
  const fs::path out = freshDir("max_steps");
  eval::EvalRunOptions o = baseOptions("random", out);
  o.limit = 1;
  o.max_steps = 20;
  const eval::EvalRunOutcome r = eval::runEvalToDirectory(o);
  ASSERT_FALSE(r.records.empty());
  for (const auto& rec : r.records) {
    EXPECT_EQ(rec.steps, 20) << rec.episode_id;
    EXPECT_EQ(rec.termination, metrics::Termination::Timeout) << rec.episode_id;
  }
  EXPECT_NE(readFile(out / "config.yaml").find("max_steps: 20"), std::string::npos);
  EXPECT_NE(readFile(out / "table.md").find("random (max 20 steps)"), std::string::npos) << readFile(out / "table.md");
  // A resume under the protocol's 500 would mix two budgets into one row.
  o.resume = true;
  o.max_steps = 500;
  try {
    eval::runEvalToDirectory(o);
    ADD_FAILURE() << "a resume with another --max-steps was accepted";
  } catch (const navbench::Error& e) {
    EXPECT_NE(std::string(e.what()).find("protocol"), std::string::npos) << e.what();
  }
  o.max_steps = 0;
  EXPECT_THROW(eval::runEvalToDirectory(o), navbench::Error);
}

TEST(EvalQuick, SameResultsWithOneAndTwoThreads) {
  auto o1 = baseOptions("random", freshDir("t1"));
  o1.threads = 1;
  o1.limit = 2;
  auto o2 = baseOptions("random", freshDir("t2"));
  o2.threads = 2;
  o2.limit = 2;
  const auto r1 = eval::runEvalToDirectory(o1);
  const auto r2 = eval::runEvalToDirectory(o2);
  EXPECT_EQ(readFile(fs::path(o1.out) / "table.csv"), readFile(fs::path(o2.out) / "table.csv"));
  EXPECT_EQ(readFile(fs::path(o1.out) / "table.md"), readFile(fs::path(o2.out) / "table.md"));
  expectSameRecords(r1.records, r2.records);
}

/// Starts the CLI and returns once `log` holds `n` records (or after 50 s).
pid_t spawnUntilRecords(const std::vector<std::string>& args, const fs::path& errFile, const fs::path& log,
                        size_t n) {
  const pid_t pid = spawnCli(args, errFile);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(50);
  while ((!fs::exists(log) || lineCount(log) < n) && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return pid;
}

TEST(EvalQuick, KilledRunResumesToTheSameTable) {
  const fs::path ref = freshDir("kill_ref");
  const fs::path killed = freshDir("kill_run");
  ASSERT_EQ(runCli(evalArgs("random", ref, "2")).status, 0);

  const fs::path errFile = killed.string() + ".err";
  const pid_t pid = spawnUntilRecords(evalArgs("random", killed, "2"), errFile, killed / "episodes.jsonl", 3);
  const fs::path log = killed / "episodes.jsonl";
  ::kill(pid, SIGKILL);
  const CliResult k = waitCli(pid, errFile);
  ASSERT_EQ(k.status, 128 + SIGKILL) << "the run finished before it could be killed";
  const size_t before = metrics::readRunLog(log).records.size();
  EXPECT_GE(before, 3u);
  EXPECT_LT(before, metrics::readRunDir(ref).records.size());
  EXPECT_FALSE(fs::exists(killed / "table.csv"));

  auto args = evalArgs("random", killed, "2");
  args.push_back("--resume");
  const CliResult r = runCli(args);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(readFile(killed / "table.csv"), readFile(ref / "table.csv"));
  EXPECT_EQ(readFile(killed / "table.md"), readFile(ref / "table.md"));
  expectSameRecords(metrics::readRunDir(killed).records, metrics::readRunDir(ref).records);
  // The resumed session is recorded beside the first.
  const std::string provText = readFile(killed / "provenance.json");
  const auto prov = nlohmann::json::parse(provText);
  ASSERT_EQ(prov["resumed_sessions"].size(), 1u);
  EXPECT_GT(prov["resumed_sessions"][0]["episodes_run"].get<int>(), 0);
  // Resuming the finished run runs nothing and adds no session to its provenance.
  const CliResult again = runCli(args);
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_EQ(readFile(killed / "provenance.json"), provText);
  EXPECT_EQ(readFile(killed / "table.csv"), readFile(ref / "table.csv"));
}

TEST(EvalQuick, TermFinishesTheRunningEpisodesAndSavesTheRow) {
  const fs::path ref = freshDir("term_ref");
  const fs::path stopped = freshDir("term_run");
  ASSERT_EQ(runCli(evalArgs("random", ref, "2")).status, 0);

  const fs::path errFile = stopped.string() + ".err";
  const pid_t pid = spawnUntilRecords(evalArgs("random", stopped, "2"), errFile, stopped / "episodes.jsonl", 3);
  const fs::path log = stopped / "episodes.jsonl";
  ::kill(pid, SIGTERM);
  int st = 0;
  ::waitpid(pid, &st, 0);
  // It exits by itself, 128 + SIGTERM, instead of dying of the signal.
  ASSERT_TRUE(WIFEXITED(st)) << "killed by signal " << (WIFSIGNALED(st) ? WTERMSIG(st) : 0);
  ASSERT_EQ(WEXITSTATUS(st), 128 + SIGTERM) << readFile(errFile);
  EXPECT_NE(readFile(errFile).find("--resume"), std::string::npos);
  const size_t saved = metrics::readRunLog(log).records.size();
  EXPECT_GE(saved, 3u);
  EXPECT_LT(saved, metrics::readRunDir(ref).records.size()) << "the run finished before it could be stopped";
  // The sitting's figures count exactly the records it wrote, and the row's table is written.
  const auto prov = nlohmann::json::parse(readFile(stopped / "provenance.json"));
  EXPECT_EQ(prov["episodes_run"].get<size_t>(), saved);
  EXPECT_TRUE(fs::exists(stopped / "table.csv"));

  auto args = evalArgs("random", stopped, "2");
  args.push_back("--resume");
  const CliResult r = runCli(args);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(readFile(stopped / "table.csv"), readFile(ref / "table.csv"));
  expectSameRecords(metrics::readRunDir(stopped).records, metrics::readRunDir(ref).records);
}

TEST(EvalQuick, TruncatedLastRecordIsRedone) {
  auto o = baseOptions("oracle", freshDir("trunc"));
  o.limit = 1;
  const auto full = eval::runEvalToDirectory(o);
  const fs::path log = fs::path(o.out) / "episodes.jsonl";
  // Cut the last record in half, as a kill mid-write would.
  std::string text = readFile(log);
  const size_t lastStart = text.rfind('\n', text.size() - 2) + 1;
  text.resize(lastStart + (text.size() - lastStart) / 2);
  std::ofstream(log, std::ios::binary | std::ios::trunc) << text;
  o.resume = true;
  const auto resumed = eval::runEvalToDirectory(o);
  EXPECT_EQ(resumed.skipped, full.records.size() - 1);
  expectSameRecords(resumed.records, full.records);
}

TEST(EvalQuick, AgentThatThrowsIsRecordedAndTheRunGoesOn) {
  // An agent that fails on every third reset and at its 5th action otherwise.
  class Flaky : public agents::Agent {
   public:
    void reset(const agents::EpisodeStart& s) override {
      steps_ = 0;
      if (s.seed % 3 == 0) throw std::runtime_error("bad goal image");
    }
    sim::Action act(const agents::StepObservation&) override {
      if (++steps_ == 5) throw std::runtime_error("policy exploded");
      return sim::Action::TurnLeft;
    }
    int steps_ = 0;
  };
  // The model counts its loads: an agent error makes a fresh agent state,
  // never a second model.
  struct FlakyModel : agents::AgentModel {
    std::unique_ptr<agents::Agent> newAgent() const override { return std::make_unique<Flaky>(); }
  };
  static std::atomic<int> loads{0};
  agents::AgentRegistry registry;
  agents::AgentInfo flaky;
  flaky.name = "flaky";
  flaky.summary = "test agent";
  flaky.configure = [](agents::AgentOptions&) {
    return agents::ModelLoader([] {
      ++loads;
      return std::make_shared<const FlakyModel>();
    });
  };
  registry.add(flaky);
  const agents::AgentSpec spec = registry.resolve("flaky");
  EXPECT_EQ(loads, 0);
  eval::EvalRequest req;
  req.episodes = eval::loadEvalEpisodes(episodesDir().string(), kScenes.string(), 1);
  req.threads = 2;
  req.batch = 3;
  req.sim.camera.width = 16;
  req.sim.camera.height = 12;
  std::mutex m;
  std::vector<metrics::EpisodeResult> got;
  req.on_result = [&](const metrics::EpisodeResult& r) {
    std::lock_guard<std::mutex> lock(m);
    got.push_back(r);
  };
  eval::runEvaluation(spec, req);
  ASSERT_EQ(got.size(), req.episodes.size());
  for (const auto& r : got) {
    EXPECT_EQ(r.termination, metrics::Termination::AgentError);
    EXPECT_FALSE(r.success);
    EXPECT_NE(r.message.find("threw"), std::string::npos) << r.message;
    // Turns only: the agent never left its start.
    EXPECT_DOUBLE_EQ(r.path_length, 0.0);
  }
  EXPECT_EQ(loads, 1);
}

TEST(EvalQuick, SameRecordsForAnyBatchAndThreadCount) {
  // Agents deterministic per episode give identical records whatever the
  // batch size B and worker count K (records compared by episode key).
  for (const char* agent : {"random", "oracle"}) {
    auto o1 = baseOptions(agent, freshDir(std::string("b1_") + agent));
    o1.threads = 1;
    o1.batch = 1;
    o1.limit = 2;
    auto o4 = baseOptions(agent, freshDir(std::string("b4_") + agent));
    o4.threads = 2;
    o4.batch = 4;
    o4.limit = 2;
    const auto r1 = eval::runEvalToDirectory(o1);
    const auto r4 = eval::runEvalToDirectory(o4);
    ASSERT_GE(r1.records.size(), 8u);
    expectSameRecords(r1.records, r4.records);
    EXPECT_EQ(readFile(fs::path(o1.out) / "table.csv"), readFile(fs::path(o4.out) / "table.csv"));
    const auto prov = nlohmann::json::parse(readFile(fs::path(o4.out) / "provenance.json"));
    EXPECT_EQ(prov["batch"], 4);
    EXPECT_EQ(prov["workers"], 2);
  }
}

TEST(EvalQuick, ProvenanceHashesEveryModelFile) {
  const fs::path dir = freshDir("model_files");
  fs::create_directories(dir / "model");
  std::ofstream(dir / "model" / "weights.bin", std::ios::binary) << "a";
  std::ofstream(dir / "agent.yaml") << "weights: model/weights.bin\n";
  struct Model : agents::AgentModel {
    std::unique_ptr<agents::Agent> newAgent() const override {
      return agents::AgentRegistry::builtin().resolve("random").model()->newAgent();
    }
  };
  agents::AgentRegistry registry;
  agents::AgentInfo weighted;
  weighted.name = "weighted";
  weighted.summary = "test agent";
  weighted.configure = [](agents::AgentOptions& o) {
    o.getModelFile("weights", "");
    return agents::ModelLoader([] { return std::make_shared<const Model>(); });
  };
  weighted.sensors = {false, false};
  registry.add(weighted);
  auto o = baseOptions("weighted", dir / "run");
  o.registry = &registry;
  o.agent_config = (dir / "agent.yaml").string();
  o.limit = 1;
  eval::runEvalToDirectory(o);
  const auto prov = nlohmann::json::parse(readFile(dir / "run" / "provenance.json"));
  ASSERT_EQ(prov["model_files"].size(), 1u);
  EXPECT_EQ(prov["model_files"][0]["path"], fs::weakly_canonical(dir / "model" / "weights.bin").string());
  EXPECT_EQ(prov["model_files"][0]["bytes"], 1);
  EXPECT_EQ(prov["model_files"][0]["fnv1a64"], "af63dc4c8601ec8c");  // FNV-1a 64 of "a"
  // config.yaml records the resolved (absolute) path.
  EXPECT_NE(readFile(dir / "run" / "config.yaml").find(fs::weakly_canonical(dir / "model").string()),
            std::string::npos);
}

TEST(EvalQuick, SeedsComeFromEpisodeIdentity) {
  auto eps = eval::loadEvalEpisodes(episodesDir().string(), kScenes.string(), 1);
  ASSERT_GE(eps.size(), 2u);
  EXPECT_EQ(eval::episodeSeed(eps[0].episode), eval::episodeSeed(eps[0].episode));
  EXPECT_NE(eval::episodeSeed(eps[0].episode), eval::episodeSeed(eps[1].episode));
  auto moved = eps[0].episode;
  moved.start.position[0] += 1.0;  // the seed names the episode, not its geometry
  EXPECT_EQ(eval::episodeSeed(moved), eval::episodeSeed(eps[0].episode));
}

// ---- bad input: clear error, non-zero exit, nothing lost ----

class EvalBadInput : public ::testing::Test {
 protected:
  void SetUp() override {
    run_ = freshDir("bad_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    auto o = baseOptions("oracle", run_);
    o.limit = 1;
    o.threads = 1;
    eval::runEvalToDirectory(o);
    log_ = readFile(run_ / "episodes.jsonl");
    config_ = readFile(run_ / "config.yaml");
    ASSERT_FALSE(log_.empty());
  }
  void expectUntouched() {
    EXPECT_EQ(readFile(run_ / "episodes.jsonl"), log_);
    EXPECT_EQ(readFile(run_ / "config.yaml"), config_);
  }
  std::vector<std::string> args(const std::string& agent) {
    auto a = evalArgs(agent, run_, "1");
    a.push_back("--resume");
    return a;
  }
  fs::path run_;
  std::string log_, config_;
};

TEST_F(EvalBadInput, UnknownAgent) {
  const CliResult r = runCli(args("feudal"));
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("unknown agent 'feudal'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("oracle"), std::string::npos) << r.err;
  expectUntouched();
}

TEST_F(EvalBadInput, MissingEpisodesDir) {
  auto a = args("oracle");
  const auto it = std::find(a.begin(), a.end(), "--episodes");
  *(it + 1) = "/nonexistent/episodes";
  const CliResult r = runCli(a);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("/nonexistent/episodes"), std::string::npos) << r.err;
  expectUntouched();
}

TEST_F(EvalBadInput, EpisodesNamingAMissingScene) {
  const fs::path scenes = freshDir("scenes_without_one");
  fs::create_directories(scenes);  // exists, but holds no home
  auto a = args("oracle");
  const auto it = std::find(a.begin(), a.end(), "--scenes");
  *(it + 1) = scenes.string();
  const CliResult r = runCli(a);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("test_0"), std::string::npos) << r.err;  // names the scene id
  expectUntouched();
}

TEST_F(EvalBadInput, MalformedAgentConfig) {
  const fs::path cfg = run_.string() + "_agent.yaml";
  std::ofstream(cfg) << "stop_radius: [0.5\n";
  auto a = args("oracle");
  a.push_back("--agent-config");
  a.push_back(cfg.string());
  CliResult r = runCli(a);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find(cfg.string()), std::string::npos) << r.err;
  std::ofstream(cfg, std::ios::trunc) << "stop_radius: 0.5\nstop_radus: 1\n";
  r = runCli(a);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("stop_radus"), std::string::npos) << r.err;
  expectUntouched();
}

TEST_F(EvalBadInput, ExistingRunWithoutResume) {
  auto a = evalArgs("oracle", run_, "1");
  const CliResult r = runCli(a);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("--resume"), std::string::npos) << r.err;
  expectUntouched();
}

TEST_F(EvalBadInput, ResumeWithDifferentOptions) {
  const fs::path cfg = run_.string() + "_agent2.yaml";
  std::ofstream(cfg) << "stop_radius: 0.5\n";
  auto a = args("oracle");
  a.push_back("--agent-config");
  a.push_back(cfg.string());
  const CliResult r = runCli(a);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("agent_options"), std::string::npos) << r.err;
  expectUntouched();
}

TEST(Progress, LogLinesCountEpisodes) {
  std::FILE* f = std::tmpfile();
  {
    navbench::Progress p("oracle", 10, 2, navbench::Progress::Style::Log, f, 0.0);
    p.episodeDone(true, 40);
    p.episodeDone(false, 500);
    EXPECT_NE(p.line().find("4/10 episodes"), std::string::npos) << p.line();
    EXPECT_NE(p.line().find("success 50.0%"), std::string::npos) << p.line();
  }
  std::rewind(f);
  char buf[4096] = {};
  const size_t n = std::fread(buf, 1, sizeof buf - 1, f);
  std::fclose(f);
  const std::string text(buf, n);
  EXPECT_NE(text.find("oracle: 3/10 episodes, success 100.0%"), std::string::npos) << text;
  EXPECT_NE(text.find("oracle: 4/10 episodes"), std::string::npos) << text;
  EXPECT_EQ(text.find('\r'), std::string::npos);  // no terminal codes in a log
}
