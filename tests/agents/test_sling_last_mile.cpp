// SLING's last-mile wrapper: dead reckoning and the drive rule against
// hand-computed answers; the wrapped agent acts (and sees every frame) while
// there is no estimate, its errors stay its own, and the wrapper tries an
// estimate on its schedule and on frames the wrapped agent described; in a generated train home
// the wrapper, around an agent that only turns, drives to goals 1.5 m ahead and
// every time it stops it is within the success radius; the registry entry
// "<agent>+sling" checks its options and names a bad one.
#include "agents/sling/LastMile.h"

#include "agents/DetWorker.h"
#include "core/Error.h"
#include "scenes/HomeGenerator.h"
#include "scenes/SceneSet.h"
#include "sim/CollisionWorld.h"
#include "sim/Simulator.h"
#include "support/TestScenes.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <functional>

namespace navbench::sling {
namespace {
using namespace navbench::perception;

constexpr double kDeg = M_PI / 180.0;

TEST(SlingLastMile, DeadReckoningRotatesAndAdvancesTheTarget) {
  const Protocol c;  // 15 degree turns, 0.25 m steps
  GoalTarget t{1.0, 0.0};
  t = deadReckon(t, sim::Action::TurnLeft, false, c);  // the goal ahead is now 15 degrees to the right
  EXPECT_NEAR(t.forward, std::cos(15 * kDeg), 1e-12);
  EXPECT_NEAR(t.left, -std::sin(15 * kDeg), 1e-12);
  t = deadReckon(t, sim::Action::TurnRight, false, c);
  EXPECT_NEAR(t.forward, 1.0, 1e-12);
  EXPECT_NEAR(t.left, 0.0, 1e-12);
  EXPECT_NEAR(deadReckon(t, sim::Action::MoveForward, false, c).forward, 0.75, 1e-12);
  EXPECT_NEAR(deadReckon(t, sim::Action::MoveForward, true, c).forward, 1.0, 1e-12);  // it hit something
  // Six left turns (90 degrees): a goal 1 m to the left is straight ahead.
  GoalTarget side{0.0, 1.0};
  for (int i = 0; i < 6; ++i) side = deadReckon(side, sim::Action::TurnLeft, false, c);
  EXPECT_NEAR(side.forward, 1.0, 1e-12);
  EXPECT_NEAR(side.left, 0.0, 1e-12);
  // Another protocol's steps are the ones reckoned: 30 degree turns, 0.5 m.
  Protocol coarse;
  coarse.turn_deg = 30.0f;
  coarse.forward_step_m = 0.5f;
  const GoalTarget turned = deadReckon({1.0, 0.0}, sim::Action::TurnRight, false, coarse);
  EXPECT_NEAR(turned.forward, std::cos(30 * kDeg), 1e-6);
  EXPECT_NEAR(turned.left, std::sin(30 * kDeg), 1e-6);
  EXPECT_NEAR(deadReckon({1.0, 0.0}, sim::Action::MoveForward, false, coarse).forward, 0.5, 1e-12);
}

TEST(SlingLastMile, DriveRule) {
  const LastMileConfig c;
  const cv::Mat open(480, 640, CV_32FC1, cv::Scalar(3.0f)), wall(480, 640, CV_32FC1, cv::Scalar(0.3f));
  sim::Action a = sim::Action::MoveForward;
  ASSERT_TRUE(driveTowards({0.4, 0.2}, open, c, a));  // 0.45 m away
  EXPECT_EQ(a, sim::Action::Stop);
  ASSERT_TRUE(driveTowards({1.0, 1.0}, open, c, a));  // 45 degrees left
  EXPECT_EQ(a, sim::Action::TurnLeft);
  ASSERT_TRUE(driveTowards({1.0, -0.5}, open, c, a));
  EXPECT_EQ(a, sim::Action::TurnRight);
  ASSERT_TRUE(driveTowards({2.0, 0.1}, open, c, a));  // 3 degrees off: straight on
  EXPECT_EQ(a, sim::Action::MoveForward);
  EXPECT_FALSE(driveTowards({2.0, 0.1}, wall, c, a));  // blocked: the wrapped agent steers
}

/// Always the same action; counts the frames it is shown. An agent whose
/// action is MoveForward fails on its third frame. Every `describe_every`-th
/// frame it describes the frame's keypoints, as FeudalNav's goal check does.
class ScriptedModel final : public agents::AgentModel {
 public:
  explicit ScriptedModel(sim::Action a, int every = 0) : action(a), describe_every(every) {}
  class State final : public agents::Agent {
   public:
    explicit State(const ScriptedModel& m) : model(m) {}
    void reset(const agents::EpisodeStart&) override {}
    sim::Action act(const agents::StepObservation& obs) override {
      const int frame = ++model.frames;
      if (model.describe_every > 0 && frame % model.describe_every == 0 && obs.memo)
        describeShared(perception::KeypointMatcher{}, obs.rgb, obs.memo.get());
      if (model.action == sim::Action::MoveForward && frame == 3) fail("scripted failure");
      return model.action;
    }
    const ScriptedModel& model;
  };
  std::unique_ptr<agents::Agent> newAgent() const override { return std::make_unique<State>(*this); }
  sim::Action action;
  int describe_every;
  mutable std::atomic<int> frames{0};
};

TEST(SlingLastMile, WithoutAnEstimateTheWrappedAgentActs) {
  for (const sim::Action inner_action : {sim::Action::TurnRight, sim::Action::MoveForward}) {
    const auto inner = std::make_shared<ScriptedModel>(inner_action, 4);
    LastMileConfig config;
    config.check_every = 3;
    const auto model = withLastMile(inner, config);
    auto agent = model->newAgent();
    agents::EpisodeStart start;
    start.goal.rgb = cv::Mat(480, 640, CV_8UC3, cv::Scalar(90, 90, 90));  // no keypoints: never an estimate
    start.goal.depth = cv::Mat(480, 640, CV_32FC1, cv::Scalar(2.0f));
    agent->reset(start);
    agents::StepObservation obs;
    obs.rgb = cv::Mat(480, 640, CV_8UC3, cv::Scalar(30, 140, 60));
    obs.depth = cv::Mat(480, 640, CV_32FC1, cv::Scalar(2.0f));
    std::vector<agents::Agent*> batch{agent.get()};
    // The wrapper tries an estimate (its keypoints and match: two memo
    // entries) on the first frame, every 3rd step after its last try, and on
    // every frame the wrapped agent described (4, 8), finding its keypoints.
    const std::vector<size_t> memo_entries{2, 0, 0, 2, 0, 0, 2, 2, 0};
    for (int step = 1; step <= static_cast<int>(memo_entries.size()); ++step) {
      obs.memo = std::make_shared<FrameMemo>();
      std::vector<sim::Action> actions(1, sim::Action::Stop);
      std::vector<std::string> errors(1);
      model->actBatch(batch, {obs}, actions, errors);
      EXPECT_EQ(inner->frames, step);
      if (inner_action == sim::Action::MoveForward && step == 3) {
        EXPECT_NE(errors[0].find("scripted failure"), std::string::npos);
        break;
      }
      EXPECT_TRUE(errors[0].empty()) << errors[0];
      EXPECT_EQ(actions[0], inner_action);
      EXPECT_EQ(obs.memo->size(), memo_entries[static_cast<size_t>(step - 1)]) << "step " << step;
    }
  }
}

TEST(SlingLastMile, DrivesToAGoalAheadAndStopsWithinTheRadius) {
  const auto inner = std::make_shared<ScriptedModel>(sim::Action::TurnLeft);  // never gets anywhere alone
  const auto model = withLastMile(inner, LastMileConfig{});
  int episodes = 0, stopped = 0, reached = 0;
  for (size_t h = 0; h < 2; ++h) {
    const scenes::Home home = scenes::generateHome(scenes::sceneSet("train").at(h).seed);
    const auto scene = std::make_shared<const sim::Scene>(home.scene);
    const auto world = std::make_shared<const sim::CollisionWorld>(*scene);
    sim::Simulator sim(scene, world);
    for (const auto& room : home.layout.rooms) {
      for (int q = 0; q < 4 && episodes < 4 * static_cast<int>(h + 1); ++q) {
        sim::Pose start;
        start.position = room.free_position;
        start.yaw = static_cast<float>(q * 90.0 * kDeg);
        sim::Pose goal = start;
        goal.position += start.forward() * 1.5f;
        // The way must be open: the goal spot clear of furniture, nothing
        // within 2.6 m at eye level ahead, the near floor window clear.
        if (!testing::clearSpot(home.layout, goal.position.x(), goal.position.z(), 0.35f)) continue;
        const cv::Mat& depth = sim.reset(start).depth;
        if (depth.at<float>(depth.rows / 2, depth.cols / 2) < 2.6f || agents::detWindowDepth(depth) < 1.0) continue;
        const sim::Observation goal_view = sim.renderAt(goal);
        agents::EpisodeStart es;
        es.goal.rgb = goal_view.rgb.clone();
        es.goal.depth = goal_view.depth.clone();
        auto agent = model->newAgent();
        agent->reset(es);
        const sim::Observation* obs = &sim.reset(start);
        // Turn away first, so the goal starts out of view: the wrapped agent
        // turns until the goal is seen, then the wrapper drives.
        for (int i = 0; i < 6; ++i) obs = &sim.step(sim::Action::TurnRight);
        ++episodes;
        constexpr int kSteps = 45;  // a full turn (24) and the drive
        int steps = 0;
        for (; steps < kSteps; ++steps) {
          const sim::Action a = agent->act({obs->rgb, obs->depth, obs->collided, nullptr});
          if (a == sim::Action::Stop) break;
          obs = &sim.step(a);
        }
        const float d = (obs->pose.position - goal.position).norm();
        std::printf("%s yaw %d: %s %.2f m from the goal after %d steps, wrapped agent shown %d frames\n",
                    room.name.c_str(), q * 90, steps < kSteps ? "stopped" : "gave up", d, steps, inner->frames.load());
        if (steps == kSteps) continue;  // never recognised the goal: the wrapped agent kept turning
        ++stopped;
        reached += d <= 1.0f ? 1 : 0;
      }
    }
  }
  // Every stop is within the success radius; most goals are recognised.
  EXPECT_GE(stopped, 3) << "of " << episodes;
  EXPECT_EQ(reached, stopped);
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(SlingLastMile, RegistryEntryWrapsAnAgentAndChecksItsOptions) {
  agents::AgentRegistry r = agents::AgentRegistry::builtin();
  r.add(lastMileAgentInfo(*r.find("random")));
  const agents::AgentSpec spec = r.resolve("random+sling", "sling_stop_radius_m: 0.3\n", "inline");
  EXPECT_NE(spec.optionsYaml().find("sling_stop_radius_m: 0.3"), std::string::npos) << spec.optionsYaml();
  EXPECT_TRUE(spec.sensors().rgb && spec.sensors().depth);
  EXPECT_NE(spec.model()->newAgent(), nullptr);
  for (const char* bad : {"sling_stop_radius_m: 1.5", "sling_aim_deg: 0", "sling_min_matches: 3", "sling_hfov_deg: 90" /* the protocol's, not an option */,
                          "sling_check_every: 0"}) {
    const std::string msg = errorOf([&] { r.resolve("random+sling", bad, "my.yaml"); });
    EXPECT_NE(msg.find("my.yaml"), std::string::npos) << bad << ": " << msg;
    EXPECT_NE(msg.find(std::string(bad).substr(0, std::string(bad).find(':'))), std::string::npos) << msg;
  }
  EXPECT_NE(errorOf([&] { r.resolve("random+sling", "sling_stop_radus_m: 0.3", "my.yaml"); }).find("sling_stop_radus_m"),
            std::string::npos);
}

}  // namespace
}  // namespace navbench::sling
