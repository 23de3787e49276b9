// The evaluation's sim settings (--sim-config): the YAML and its errors, and
// runs under actuation noise, pose noise and sliding off on the quick
// episodes: records independent of batches and threads, resumed runs equal
// to whole ones, rows and config.yaml naming the settings, and defaults that
// write nothing new (earlier run directories still resume).
#include "agents/AgentRegistry.h"
#include "eval/EvalRun.h"
#include "eval/RunDirectory.h"
#include "eval/SimSettings.h"
#include "metrics/RunLog.h"
#include "core/Error.h"

#include "eval/EvalTestData.h"
#include "support/TestFiles.h"

#include <gtest/gtest.h>

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

#include <sys/wait.h>

using namespace navbench;
namespace fs = std::filesystem;

namespace {

fs::path freshDir(const std::string& name) { return navbench::testing::freshTestDir("sim_settings_test", name); }

std::string readFile(const fs::path& p) { return navbench::testing::fileBytes(p); }

std::string errorOf(const std::string& yaml) {
  try {
    eval::parseSimSettings(yaml, "cfg.yaml");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

eval::EvalRunOptions options(const std::string& agent, const fs::path& out) {
  eval::EvalRunOptions o;
  o.agent = agent;
  o.episodes_dir = navbench::testing::evalEpisodesDir().string();
  o.scenes_dir = navbench::testing::kEvalScenes.string();
  o.out = out.string();
  o.threads = 1;
  o.limit = 2;
  o.width = 32;
  o.height = 24;
  o.progress = navbench::Progress::Style::Quiet;
  o.fsync_each = false;
  return o;
}

std::vector<std::string> sortedLines(const std::vector<metrics::EpisodeResult>& records) {
  std::vector<std::string> lines;
  for (metrics::EpisodeResult r : records) {
    r.wall_seconds = 0.0;
    lines.push_back(metrics::toJsonLine(r));
  }
  std::sort(lines.begin(), lines.end());
  return lines;
}

eval::SimSettings shipped(const std::string& name) {
  return eval::readSimSettings(std::string(NAVBENCH_SOURCE_DIR) + "/configs/sim/" + name);
}

}  // namespace

TEST(SimSettings, ShippedFilesParseAndRoundTrip) {
  const eval::SimSettings habitat = shipped("locobot-habitat.yaml");
  EXPECT_TRUE(habitat.sliding);
  EXPECT_FLOAT_EQ(habitat.actuation.forward_std_m, 0.0775f);
  EXPECT_FLOAT_EQ(habitat.actuation.turn_std_deg, 6.27f);
  EXPECT_FALSE(habitat.pose.active());
  EXPECT_EQ(eval::simSettingsLabel(habitat), "actuation noise");
  const eval::SimSettings nrns = shipped("nrns-noise.yaml");
  EXPECT_FALSE(nrns.pose.accumulate);
  EXPECT_FLOAT_EQ(nrns.pose.position_std_m, 0.01f);
  EXPECT_EQ(eval::simSettingsLabel(nrns), "actuation noise, pose noise");
  const eval::SimSettings walls = shipped("no-sliding.yaml");
  EXPECT_FALSE(walls.sliding);
  EXPECT_EQ(eval::simSettingsLabel(walls), "no sliding");
  EXPECT_TRUE(eval::SimSettings{}.isDefault());
  EXPECT_EQ(eval::simSettingsLabel(eval::SimSettings{}), "");
  for (const eval::SimSettings& s : {habitat, nrns, walls}) {
    YAML::Emitter e;
    e << eval::simSettingsNode(s);
    const eval::SimSettings back = eval::parseSimSettings(e.c_str(), "round trip");
    EXPECT_EQ(back.sliding, s.sliding);
    EXPECT_TRUE(back.actuation == s.actuation);
    EXPECT_TRUE(back.pose == s.pose);
  }
}

TEST(SimSettings, BadFilesAreNamedErrors) {
  EXPECT_NE(errorOf("sliding: maybe").find("cfg.yaml: 'sliding' must be true or false"), std::string::npos);
  EXPECT_NE(errorOf("slidding: false").find("unknown field 'slidding'"), std::string::npos);
  EXPECT_NE(errorOf("actuation_noise: {forward_sd_m: 0.1}").find("unknown field 'actuation_noise.forward_sd_m'"),
            std::string::npos);
  EXPECT_NE(errorOf("actuation_noise: {turn_std_deg: -2}").find("turn_std_deg must be a finite number >= 0"),
            std::string::npos);
  EXPECT_NE(errorOf("pose_noise: {position_std_m: lots}").find("'pose_noise.position_std_m' must be a number"),
            std::string::npos);
  EXPECT_NE(errorOf("pose_noise: {yaw_std_deg: .nan}").find("must be finite"), std::string::npos);
  EXPECT_NE(errorOf("pose_noise: 3").find("'pose_noise' must be a mapping"), std::string::npos);
  EXPECT_NE(errorOf("[1, 2]").find("expected a mapping"), std::string::npos);
  EXPECT_NE(errorOf("a: [").find("not valid YAML"), std::string::npos);
  EXPECT_TRUE(errorOf("").empty());  // an empty file: the defaults
  try {
    eval::readSimSettings("no/such/sim.yaml");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no/such/sim.yaml"), std::string::npos);
  }
}

TEST(SimSettings, NoisyRunsGiveTheSameRecordsForAnyBatchAndResume) {
  auto one = options("oracle", freshDir("noisy_b1"));
  one.sim_settings = shipped("locobot-habitat.yaml");
  auto four = one;
  four.out = freshDir("noisy_b4").string();
  four.threads = 2;
  four.batch = 4;
  const auto a = eval::runEvalToDirectory(one);
  const auto b = eval::runEvalToDirectory(four);
  ASSERT_GE(a.records.size(), 8u);
  EXPECT_EQ(sortedLines(a.records), sortedLines(b.records));
  // The noise acts: the oracle's walks differ from the noise-free ones.
  auto ideal = options("oracle", freshDir("ideal"));
  const auto c = eval::runEvalToDirectory(ideal);
  EXPECT_NE(sortedLines(a.records), sortedLines(c.records));
  // A run cut after three records and resumed equals the whole run.
  const fs::path log = fs::path(one.out) / "episodes.jsonl";
  std::istringstream lines(readFile(log));
  std::string kept, line;
  for (int i = 0; i < 3 && std::getline(lines, line); ++i) kept += line + "\n";
  std::ofstream(log, std::ios::trunc) << kept;
  one.resume = true;
  const auto resumed = eval::runEvalToDirectory(one);
  EXPECT_EQ(resumed.skipped, 3u);
  EXPECT_EQ(sortedLines(resumed.records), sortedLines(b.records));
  // config.yaml records the settings; rows name them.
  const YAML::Node config = YAML::LoadFile((fs::path(one.out) / "config.yaml").string());
  EXPECT_EQ(config["sim_label"].as<std::string>(), "actuation noise");
  EXPECT_EQ(config["sim_settings"]["actuation_noise"]["forward_std_m"].as<double>(), 0.0775);
  ASSERT_FALSE(resumed.table.empty());
  EXPECT_EQ(resumed.table[0].agent.rfind("oracle (actuation noise)", 0), 0u) << resumed.table[0].agent;
  EXPECT_EQ(eval::readRunConfig(one.out).sim_label, "actuation noise");
  const std::string provenance = readFile(fs::path(one.out) / "provenance.json");
  EXPECT_NE(provenance.find("\"forward_std_m\": 0.0775"), std::string::npos) << provenance;
  // The defaults add nothing to config.yaml.
  const YAML::Node plain = YAML::LoadFile((fs::path(ideal.out) / "config.yaml").string());
  EXPECT_FALSE(plain["sim_settings"]);
  EXPECT_FALSE(plain["sim_label"]);
  // A changed setting is a different run: resume refuses it.
  one.sim_settings = shipped("no-sliding.yaml");
  EXPECT_THROW(eval::runEvalToDirectory(one), Error);
}

TEST(SimSettings, PoseNoiseChangesWhatTheAgentReadsNotWhereItGoes) {
  // An agent that reads pose but walks a fixed pattern: the noisy readings
  // differ from the true ones (the noise-free run's readings), by no more
  // than NRNS's non-accumulating sensor allows, and the walks are the same.
  static std::mutex m;
  static std::map<std::pair<bool, uint64_t>, std::vector<sim::Pose>> readings;
  static bool noisy = false;
  class Walker : public agents::Agent {
   public:
    void reset(const agents::EpisodeStart& s) override {
      pose_ = s.pose;
      seed_ = s.seed;
      steps_ = 0;
    }
    sim::Action act(const agents::StepObservation&) override {
      {
        std::lock_guard<std::mutex> lock(m);
        readings[{noisy, seed_}].push_back(pose_->pose());
      }
      if (++steps_ > 30) return sim::Action::Stop;
      return steps_ % 4 == 0 ? sim::Action::TurnLeft : sim::Action::MoveForward;
    }
    const agents::PoseSensor* pose_ = nullptr;
    uint64_t seed_ = 0;
    int steps_ = 0;
  };
  struct WalkerModel : agents::AgentModel {
    std::unique_ptr<agents::Agent> newAgent() const override { return std::make_unique<Walker>(); }
  };
  agents::AgentRegistry registry;
  agents::AgentInfo info;
  info.name = "walker";
  info.summary = "test agent that reads pose";
  info.uses_pose = true;
  info.configure = [](agents::AgentOptions&) {
    return agents::ModelLoader([] { return std::make_shared<const WalkerModel>(); });
  };
  registry.add(info);
  auto ideal = options("walker", freshDir("walker_ideal"));
  ideal.registry = &registry;
  auto withNoise = ideal;
  withNoise.out = freshDir("walker_noisy").string();
  withNoise.sim_settings.pose.position_std_m = 0.01f;
  withNoise.sim_settings.pose.accumulate = false;
  noisy = false;
  const auto a = eval::runEvalToDirectory(ideal);
  noisy = true;
  const auto b = eval::runEvalToDirectory(withNoise);
  EXPECT_EQ(sortedLines(a.records), sortedLines(b.records));  // same walks, same records
  ASSERT_FALSE(b.table.empty());
  EXPECT_NE(b.table[0].agent.find("walker (pose noise)"), std::string::npos) << b.table[0].agent;
  size_t compared = 0;
  float largest = 0.0f;
  for (const auto& [key, got] : readings) {
    if (!key.first) continue;
    const std::vector<sim::Pose>& truth = readings.at({false, key.second});
    ASSERT_EQ(got.size(), truth.size());
    EXPECT_EQ(got[0].position, truth[0].position);  // the start is read exactly
    for (size_t i = 1; i < got.size(); ++i) {
      largest = std::max(largest, (got[i].position - truth[i].position).norm());
      EXPECT_EQ(got[i].yaw, truth[i].yaw);  // no heading noise configured
      ++compared;
    }
  }
  EXPECT_GT(compared, 100u);
  EXPECT_GT(largest, 0.002f);  // the noise is there
  EXPECT_LT(largest, 0.06f);   // and never accumulates beyond one step's (< 4.3 sigma on each axis)
}

TEST(SimSettings, CliRefusesABadSimConfigNamingTheField) {
  const fs::path dir = freshDir("cli");
  fs::create_directories(dir);
  const fs::path bad = dir / "bad.yaml";
  std::ofstream(bad) << "actuation_noise:\n  forward_std_m: -0.1\n";
  const fs::path err = dir / "stderr.txt";
  const std::string cmd = std::string(NAVBENCH_CLI) + " eval --agent random --episodes " +
                          navbench::testing::evalEpisodesDir().string() + " --scenes " +
                          navbench::testing::kEvalScenes.string() + " --out " + (dir / "run").string() +
                          " --sim-config " + bad.string() + " 2> " + err.string();
  const int status = std::system(cmd.c_str());
  EXPECT_NE(WEXITSTATUS(status), 0);
  const std::string text = readFile(err);
  EXPECT_NE(text.find("forward_std_m must be a finite number >= 0"), std::string::npos) << text;
  EXPECT_NE(text.find("bad.yaml"), std::string::npos) << text;
  EXPECT_FALSE(fs::exists(dir / "run"));  // nothing written
}
