// DD-PPO: PPO's arithmetic against hand-worked numbers, the vectorised
// environment's reward against distances computed from poses, the policy's
// frames against a direct render, and the trainer on a corridor where
// "forward x 8, then stop" is optimal (it must learn it), resumed
// bit-identically and the same for 1 or 2 env threads.
#include "agents/ddppo/DdppoNet.h"
#include "agents/ddppo/train/DdppoTrain.h"
#include "agents/ddppo/train/Ppo.h"
#include "core/Error.h"
#include "core/FileHash.h"
#include "episodes/Dataset.h"
#include "eval/VectorEnv.h"
#include "scenes/MeshExporter.h"
#include "support/TestScenes.h"

#include <gtest/gtest.h>
#include <torch/torch.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

namespace navbench {
namespace {

namespace fs = std::filesystem;
using ddppo::DdppoPreset;

fs::path testDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("navbench_ddppo_" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// ---- PPO's arithmetic ----

TEST(Ppo, AdvantagesMatchHandWorkedGae) {
  // gamma 0.9, lambda 0.8; the episode ends at step 2 (not_done 0 there).
  const torch::Tensor r = torch::tensor({1.0f, 0.0f, 0.0f, 1.0f, 0.0f}).view({5, 1});
  const torch::Tensor v = torch::tensor({0.5f, 0.4f, 0.3f, 0.2f, 0.1f, 0.6f}).view({6, 1});
  const torch::Tensor nd = torch::tensor({1.0f, 1.0f, 0.0f, 1.0f, 1.0f}).view({5, 1});
  const torch::Tensor a = ddppo::generalizedAdvantages(r, v, nd, 0.9, 0.8);
  // delta_4 = 0.9*0.6 - 0.1 = 0.44; delta_3 = 1 + 0.09 - 0.2 = 0.89, A_3 = 0.89 + 0.72*0.44;
  // delta_2 = -0.3 (no bootstrap past the end); delta_1 = 0.27 - 0.4, A_1 = -0.13 + 0.72*(-0.3);
  // delta_0 = 1 + 0.36 - 0.5, A_0 = 0.86 + 0.72*A_1.
  const double expected[] = {0.86 + 0.72 * (-0.13 - 0.216), -0.13 - 0.216, -0.3, 0.89 + 0.72 * 0.44, 0.44};
  for (int t = 0; t < 5; ++t) EXPECT_NEAR(a[t][0].item<float>(), expected[t], 1e-6) << "step " << t;
}

TEST(Ppo, ClippedLossMatchesHandWorkedTerms) {
  // Sample 0: uniform logits, action 1 (p 0.25) that had p 0.2: ratio 1.25,
  // clipped to 1.2, advantage +1. Sample 1: logits [ln 3, 0, 0, 0] (p 0.5),
  // action 0 that had p 0.5: ratio 1, advantage -2.
  const torch::Tensor logits = torch::tensor({0.0f, 0.0f, 0.0f, 0.0f, std::log(3.0f), 0.0f, 0.0f, 0.0f}).view({2, 4});
  const torch::Tensor actions = torch::tensor({int64_t{1}, int64_t{0}});
  const torch::Tensor old_lp = torch::tensor({std::log(0.2f), std::log(0.5f)});
  const torch::Tensor values = torch::tensor({1.0f, 0.0f}), old_values = torch::tensor({0.5f, 0.1f});
  const torch::Tensor adv = torch::tensor({1.0f, -2.0f}), ret = torch::tensor({2.0f, -1.0f});
  const ddppo::PpoTerms t = ddppo::ppoLoss(logits, actions, old_lp, values, old_values, adv, ret, {0.2, 0.5, 0.01});
  EXPECT_NEAR(t.policy.item<float>(), -(1.2 - 2.0) / 2.0, 1e-6);
  // Value: sample 0 moved 0.5 from its old value, clipped to 0.2 -> 0.7:
  // max((1-2)^2, (0.7-2)^2) = 1.69; sample 1 moved 0.1 (unclipped): 1.
  EXPECT_NEAR(t.value.item<float>(), 0.5 * (1.69 + 1.0) / 2.0, 1e-6);
  const double h0 = std::log(4.0), h1 = -(0.5 * std::log(0.5) + 3.0 / 6.0 * std::log(1.0 / 6.0));
  EXPECT_NEAR(t.entropy.item<float>(), (h0 + h1) / 2.0, 1e-5);
  EXPECT_NEAR(t.total.item<float>(), 0.4 + 0.5 * 0.6725 - 0.01 * (h0 + h1) / 2.0, 1e-5);
  EXPECT_DOUBLE_EQ(t.clip_fraction, 0.5);
}

// ---- the vectorised environment ----

/// A closed room written as a .glb, and episodes in it written as a dataset.
struct ToyWorld {
  fs::path scenes, episodes;
  std::vector<eval::EvalEpisode> items;
};

episodes::Episode episodeIn(const std::string& scene, int id, const sim::Pose& start, const sim::Pose& goal) {
  episodes::Episode e;
  e.scene_id = scene;
  e.episode_id = std::to_string(id);
  e.start = episodes::StoredPose::fromPose(start);
  e.goal = episodes::StoredPose::fromPose(goal);
  e.length_shortest = (goal.position - start.position).norm();
  return e;
}

ToyWorld writeWorld(const std::string& name, const sim::Scene& scene, const std::vector<episodes::Episode>& eps) {
  ToyWorld w;
  const fs::path root = testDir(name);
  w.scenes = root / "scenes";
  w.episodes = root / "episodes";
  fs::create_directories(w.scenes);
  scenes::writeGlb(scene, (w.scenes / eps.front().scene_id).string());
  episodes::writeDataset(w.episodes.string(), eps);
  for (const episodes::Episode& e : eps) w.items.push_back({e, (w.scenes / e.scene_id).string()});
  return w;
}

TEST(VectorEnv, RewardIsProgressInDistanceMinusSlackPlusSuccess) {
  // An open 6 x 4 m room: the geodesic is the straight line, so the reward's
  // progress term is checked against distances between the true poses.
  const sim::Pose start = testing::floorPose(1.0f, 2.0f, sim::yawTowards({1, 0, 2}, {4, 0, 2}));
  const sim::Pose goal = testing::floorPose(4.0f, 2.0f, start.yaw);
  const ToyWorld w = writeWorld("reward", testing::boxRoom(0, 0, 6, 4), {episodeIn("room.glb", 0, start, goal)});
  eval::VectorEnvConfig c;
  c.num_envs = 1;
  c.sim.render = false;
  eval::VectorEnv env(w.items, c);
  env.reset();
  const Eigen::Vector3f g = goal.position;
  double before = (env.observation(0).pose.position - g).norm(), total = 0.0;
  const std::vector<sim::Action> plan = {sim::Action::MoveForward, sim::Action::TurnLeft, sim::Action::TurnRight};
  for (int i = 0; i < 15; ++i) {
    const sim::Action a = i < 3 ? plan[static_cast<size_t>(i)] : sim::Action::MoveForward;
    env.step({a});
    const double after = (env.observation(0).pose.position - g).norm();
    EXPECT_NEAR(env.info(0).reward, -(after - before) - 1e-4, 2e-3) << "step " << i;
    if (a != sim::Action::MoveForward) EXPECT_DOUBLE_EQ(env.info(0).reward, -1e-4) << "a turn makes no progress";
    EXPECT_FALSE(env.info(0).done());
    total += env.info(0).reward;
    before = after;
  }
  // 13 forward steps of 0.25 m: 3.25 m along the line, 0.25 m past the goal.
  EXPECT_NEAR(before, 0.25, 1e-3);
  env.step({sim::Action::Stop});
  const eval::EnvStepInfo& end = env.info(0);
  EXPECT_TRUE(end.terminated);
  EXPECT_FALSE(end.truncated);
  EXPECT_TRUE(end.success);
  EXPECT_EQ(end.steps, 16);
  EXPECT_NEAR(end.reward, 2.5 - 1e-4, 1e-9);
  EXPECT_NEAR(end.episode_return, total + end.reward, 1e-9);
  EXPECT_NEAR(end.episode_return, 3.0 - 0.25 - 16e-4 + 2.5, 2e-3);
  // Autoreset: the next episode already runs from its start.
  EXPECT_EQ(env.episodeSteps(0), 0);
  EXPECT_NEAR((env.observation(0).pose.position - start.position).norm(), 0.0, 1e-5);
  EXPECT_EQ(env.episodesStarted(0), 2u);
}

TEST(VectorEnv, TruncatesAtMaxStepsAndStopFarFromGoalFails) {
  const sim::Pose start = testing::floorPose(1.0f, 2.0f, 0.0f), goal = testing::floorPose(5.0f, 2.0f, 0.0f);
  const ToyWorld w = writeWorld("truncate", testing::boxRoom(0, 0, 6, 4), {episodeIn("room.glb", 0, start, goal)});
  eval::VectorEnvConfig c;
  c.num_envs = 2;
  c.threads = 2;
  c.max_steps = 3;
  c.sim.render = false;
  eval::VectorEnv env(w.items, c);
  env.reset();
  for (int i = 0; i < 2; ++i) env.step({sim::Action::TurnLeft, sim::Action::TurnLeft});
  env.step({sim::Action::TurnLeft, sim::Action::Stop});
  EXPECT_TRUE(env.info(0).truncated);
  EXPECT_FALSE(env.info(0).success);
  EXPECT_TRUE(env.info(1).terminated);
  EXPECT_FALSE(env.info(1).success);
  EXPECT_NEAR(env.info(1).reward, -1e-4, 1e-12) << "no success bonus 4 m away";
}

TEST(VectorEnv, BadConfigsAreNamedErrors) {
  const sim::Pose p = testing::floorPose(1.0f, 2.0f);
  const ToyWorld w = writeWorld("badcfg", testing::boxRoom(0, 0, 6, 4), {episodeIn("room.glb", 0, p, p)});
  eval::VectorEnvConfig c;
  c.num_envs = 0;
  EXPECT_THROW(eval::VectorEnv(w.items, c), Error);
  c.num_envs = 2;
  c.threads = 3;
  try {
    eval::VectorEnv env(w.items, c);
    FAIL() << "threads > num_envs accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("threads 3"), std::string::npos) << e.what();
  }
  c.threads = 1;
  EXPECT_THROW(eval::VectorEnv({}, c), Error);
  eval::VectorEnv env(w.items, c);
  EXPECT_THROW(env.step({sim::Action::Stop}), Error) << "one action for two envs";
}

// ---- the policy's frames ----

TEST(DdppoFrames, CropOfTheProtocolCameraMatchesADirectRender) {
  // What the agent reads at test time (640 x 480, HFOV 120, centre crop,
  // nearest pixels) against what training renders (S x S at the crop's HFOV).
  const int size = 64;
  sim::SimulatorConfig full;
  auto big = testing::simulatorOf(testing::twoRoomsWithDoor(1.0f), full);
  sim::SimulatorConfig small;
  small.camera.width = small.camera.height = size;
  small.camera.hfov_deg = static_cast<float>(ddppo::squareCropHfov(640, 480, 120.0));
  auto little = testing::simulatorOf(testing::twoRoomsWithDoor(1.0f), small);
  EXPECT_NEAR(small.camera.hfov_deg, 104.82, 0.01);  // 2 atan(tan 60 deg * 480 / 640) = 2 * 52.41 deg
  const sim::Pose pose = testing::floorPose(-2.5f, 0.5f, sim::yawTowards({-2.5f, 0, 0.5f}, {2, 0, 0}));
  std::vector<uint8_t> a(4 * size * size), b(4 * size * size);
  const sim::Observation& o1 = big->reset(pose);
  ddppo::packFrame(o1.rgb, o1.depth, size, a.data());
  const sim::Observation& o2 = little->reset(pose);
  ddppo::packFrame(o2.rgb, o2.depth, size, b.data());
  double depth_diff = 0.0;
  int depth_far = 0;
  for (int i = 0; i < size * size; ++i) {
    const int d = std::abs(int(a[3 * size * size + i]) - int(b[3 * size * size + i]));
    depth_diff += d;
    depth_far += d > 8 ? 1 : 0;  // more than 0.3 m apart: an edge pixel
  }
  EXPECT_LT(depth_diff / (size * size), 1.5) << "mean depth difference, 1/255 of 10 m";
  EXPECT_LT(depth_far, size * size / 20) << "pixels more than 0.3 m apart";
  // And a view to the side is not the same frame (the check can fail).
  const sim::Observation& o3 = little->reset(testing::floorPose(-2.5f, 0.5f, pose.yaw + 1.2f));
  ddppo::packFrame(o3.rgb, o3.depth, size, b.data());
  double other = 0.0;
  for (int i = 0; i < size * size; ++i) other += std::abs(int(a[3 * size * size + i]) - int(b[3 * size * size + i]));
  EXPECT_GT(other / (size * size), 5.0);
}

TEST(DdppoFrames, RejectsFramesItCannotRead) {
  std::vector<uint8_t> out(4 * 32 * 32);
  EXPECT_THROW(ddppo::packFrame(cv::Mat(10, 10, CV_8UC3), cv::Mat(10, 12, CV_32FC1), 32, out.data()), Error);
  EXPECT_THROW(ddppo::packFrame(cv::Mat(20, 10, CV_8UC3), cv::Mat(20, 10, CV_32FC1), 32, out.data()), Error);
  ddppo::PolicyShape s;
  s.size = 40;
  EXPECT_THROW(ddppo::DdppoNet{s}, Error);
}

// ---- the trainer ----

/// A 1.2 m wide corridor: starts along it facing its end wall, each goal 2 m
/// ahead: forward x 8, then stop, is optimal.
ToyWorld corridor(const std::string& name) {
  std::vector<episodes::Episode> eps;
  for (int i = 0; i < 6; ++i) {
    const float z = 5.0f - 0.25f * static_cast<float>(i);
    eps.push_back(episodeIn("corridor.glb", i, testing::floorPose(0.6f, z, 0.0f), testing::floorPose(0.6f, z - 2.0f, 0.0f)));
  }
  return writeWorld(name, testing::boxRoom(0, 0, 1.2f, 5.6f), eps);
}

ddppo::DdppoTrainRequest corridorRequest(const ToyWorld& w, const fs::path& out) {
  ddppo::DdppoTrainRequest r;
  r.episodes_dir = w.episodes.string();
  r.scenes = w.scenes.string();
  r.out = out.string();
  r.preset = ddppo::ddppoPreset("quick");
  r.torch_threads = 1;
  r.threads = 2;
  return r;
}

std::vector<std::string> curveRows(const fs::path& dir) {
  std::ifstream in(dir / "curve.csv");
  std::vector<std::string> rows;
  for (std::string line; std::getline(in, line);) rows.push_back(line);
  return rows;
}

TEST(DdppoTrain, LearnsTheCorridorWithinTheQuickPreset) {
  const ToyWorld w = corridor("learn");
  ddppo::DdppoTrainRequest r = corridorRequest(w, w.episodes.parent_path() / "model");
  r.val_episodes = w.episodes.string();
  const ddppo::DdppoTrainResult res = trainDdppo(r);
  EXPECT_GE(res.steps, r.preset.steps);
  const std::vector<std::string> rows = curveRows(r.out);
  ASSERT_GE(rows.size(), 3u) << "a header and a point every eval_every steps";
  double best = 0.0, best_spl = 0.0;
  for (size_t i = 1; i < rows.size(); ++i) {
    double success = 0.0, spl = 0.0;
    ASSERT_EQ(std::sscanf(rows[i].c_str(), "%*lld,%*f,%lf,%lf", &success, &spl), 2) << rows[i];
    if (success > best || (success == best && spl > best_spl)) std::tie(best, best_spl) = std::make_pair(success, spl);
  }
  EXPECT_GT(best, 0.9) << "validation success (the evaluator's protocol at 640 x 480) within " << res.steps
                       << " steps; training success at the end " << res.success;
  EXPECT_GT(best_spl, 0.5);
  const ddppo::DdppoManifest m = ddppo::readDdppoManifest((fs::path(r.out) / "model.json").string());
  EXPECT_EQ(m.steps_trained, res.steps);
  EXPECT_EQ(m.shape.size, 32);
}

TEST(DdppoTrain, ResumesBitIdenticallyAndIgnoresEnvThreads) {
  const ToyWorld w = corridor("resume");
  const fs::path root = w.episodes.parent_path();
  // Two segments of 39 updates (4 envs x 32 steps each).
  const long long segment = 39LL * 4 * 32;
  ddppo::DdppoTrainRequest whole = corridorRequest(w, root / "whole");
  whole.preset.steps = 2 * segment;
  trainDdppo(whole);

  ddppo::DdppoTrainRequest cut = corridorRequest(w, root / "cut");
  cut.preset.steps = 2 * segment;
  cut.after_checkpoint = [](long long) { throw std::runtime_error("killed"); };
  EXPECT_THROW(trainDdppo(cut), std::runtime_error);
  EXPECT_THROW(trainDdppo(corridorRequest(w, root / "cut")), Error) << "a run is there: --resume is needed";
  cut.after_checkpoint = nullptr;
  cut.resume = true;
  const ddppo::DdppoTrainResult res = trainDdppo(cut);
  EXPECT_EQ(res.steps_this_session, segment);
  EXPECT_EQ(fileFnv1aHex((root / "cut" / "policy.pt").string()), fileFnv1aHex((root / "whole" / "policy.pt").string()));

  ddppo::DdppoTrainRequest one = corridorRequest(w, root / "one");
  one.preset.steps = 2 * segment;
  one.threads = 1;
  trainDdppo(one);
  EXPECT_EQ(fileFnv1aHex((root / "one" / "policy.pt").string()), fileFnv1aHex((root / "whole" / "policy.pt").string()));

  ddppo::DdppoTrainRequest other = corridorRequest(w, root / "cut");
  other.resume = true;
  other.seed = 5;
  other.preset.steps = 3 * segment;
  try {
    trainDdppo(other);
    FAIL() << "resumed with another seed";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'seed'"), std::string::npos) << e.what();
  }
}

TEST(DdppoTrain, RefusesTheTestHomes) {
  // The evaluation fixture's episodes are in built-in test homes.
  const fs::path data = NAVBENCH_EVAL_DATA;
  fs::path episodes;
  for (const auto& e : fs::directory_iterator(data / "episodes")) episodes = e.path();
  ASSERT_FALSE(episodes.empty());
  ddppo::DdppoTrainRequest r;
  r.episodes_dir = episodes.string();
  r.scenes = (data / "scenes").string();
  r.out = (testDir("test_homes") / "m").string();
  r.preset = ddppo::ddppoPreset("quick");
  try {
    trainDdppo(r);
    FAIL() << "trained in test homes";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("home of the test set"), std::string::npos) << e.what();
  }
}

TEST(DdppoTrain, BadConfigsAreNamedErrors) {
  const ToyWorld w = corridor("bad");
  ddppo::DdppoTrainRequest r = corridorRequest(w, w.episodes.parent_path() / "m");
  r.preset.minibatches = 3;
  EXPECT_THROW(trainDdppo(r), Error);
  r = corridorRequest(w, w.episodes.parent_path() / "m");
  r.threads = 9;
  EXPECT_THROW(trainDdppo(r), Error);
  EXPECT_THROW(ddppo::ddppoPreset("huge"), Error);
  r = corridorRequest(w, w.episodes.parent_path() / "m");
  r.episodes_dir = (w.episodes.parent_path() / "missing").string();
  EXPECT_THROW(trainDdppo(r), Error);
  // A manifest of another kind is refused by name.
  const fs::path m = w.episodes.parent_path() / "model.json";
  std::ofstream(m) << R"({"kind": "nrns"})";
  try {
    ddppo::readDdppoManifest(m.string());
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("kind"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace navbench
