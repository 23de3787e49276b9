#include "agents/AgentRegistry.h"

#include "core/Error.h"

#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include <unistd.h>

using namespace navbench;
using namespace navbench::agents;
namespace fs = std::filesystem;

namespace {

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const navbench::Error& e) {
    return e.what();
  }
  return "";
}

fs::path writeTemp(const std::string& name, const std::string& text) {
  const fs::path dir = fs::temp_directory_path() / ("navbench_agents_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path p = dir / name;
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
  return p;
}

// Scripted ground truth for the oracle: a distance that shrinks by 0.25 m per
// forward step and a follower that always says MOVE_FORWARD.
class ScriptedInfo : public PrivilegedInfo {
 public:
  double euclid = 3.0;
  double geo = 4.0;
  double geodesicToGoal() override { return geo; }
  double euclideanToGoal() override { return euclid; }
  sim::Action shortestPathAction() override { return sim::Action::MoveForward; }
  sim::Pose pose() override { return {}; }
  std::vector<Eigen::Vector3f> shortestPathToGoal() override { return {}; }
  double geodesicBetween(const Eigen::Vector3f&, const Eigen::Vector3f&) override { return geo; }
};

}  // namespace

TEST(AgentRegistry, BuiltinHasBaselines) {
  const auto names = AgentRegistry::builtin().names();
  ASSERT_EQ(names.size(), 2u);
  EXPECT_EQ(names[0], "random");
  EXPECT_EQ(names[1], "oracle");
  EXPECT_TRUE(AgentRegistry::builtin().find("oracle")->privileged);
  EXPECT_FALSE(AgentRegistry::builtin().find("random")->privileged);
}

TEST(AgentRegistry, UnknownAgentListsKnownNames) {
  const std::string msg = errorOf([] { AgentRegistry::builtin().resolve("feudal"); });
  EXPECT_NE(msg.find("unknown agent 'feudal'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("random"), std::string::npos) << msg;
  EXPECT_NE(msg.find("oracle"), std::string::npos) << msg;
}

TEST(AgentRegistry, ResolvedOptionsHaveDefaults) {
  const AgentSpec spec = AgentRegistry::builtin().resolve("oracle");
  EXPECT_NE(spec.optionsYaml().find("stop_radius: 1"), std::string::npos) << spec.optionsYaml();
  EXPECT_NE(spec.optionsYaml().find("stop_on: euclidean"), std::string::npos) << spec.optionsYaml();
  EXPECT_TRUE(spec.model()->newAgent()->privileged());
}

TEST(AgentRegistry, ResolvedOptionsRoundTripThroughYaml) {
  const AgentSpec spec = AgentRegistry::builtin().resolve("oracle", "stop_radius: 0.5\nstop_on: geodesic\n", "inline");
  const AgentSpec again = AgentRegistry::builtin().resolve("oracle", spec.optionsYaml(), "again");
  EXPECT_EQ(again.optionsYaml(), spec.optionsYaml());
  EXPECT_NE(again.optionsYaml().find("stop_radius: 0.5"), std::string::npos) << again.optionsYaml();
  EXPECT_NE(again.optionsYaml().find("stop_on: geodesic"), std::string::npos) << again.optionsYaml();
}

TEST(AgentRegistry, UnknownKeyIsNamed) {
  const std::string msg = errorOf([] {
    AgentRegistry::builtin().resolve("oracle", "stop_radus: 0.5", "my.yaml");
  });
  EXPECT_NE(msg.find("my.yaml"), std::string::npos) << msg;
  EXPECT_NE(msg.find("stop_radus"), std::string::npos) << msg;
  EXPECT_NE(msg.find("stop_radius"), std::string::npos) << msg;  // the known keys
}

TEST(AgentRegistry, BadTypeIsNamed) {
  std::string msg = errorOf([] {
    AgentRegistry::builtin().resolve("oracle", "stop_radius: far", "my.yaml");
  });
  EXPECT_NE(msg.find("my.yaml"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'stop_radius' must be a number"), std::string::npos) << msg;
  msg = errorOf([] { AgentRegistry::builtin().resolve("random", "seed: 1.5", "r.yaml"); });
  EXPECT_NE(msg.find("'seed' must be an integer"), std::string::npos) << msg;
  msg = errorOf([] { AgentRegistry::builtin().resolve("oracle", "stop_on: gps", "o.yaml"); });
  EXPECT_NE(msg.find("stop_on"), std::string::npos) << msg;
  EXPECT_NE(msg.find("gps"), std::string::npos) << msg;
  msg = errorOf([] { AgentRegistry::builtin().resolve("oracle", "stop_radius: -1", "o.yaml"); });
  EXPECT_NE(msg.find("stop_radius"), std::string::npos) << msg;
  msg = errorOf([] { AgentRegistry::builtin().resolve("oracle", "stop_radius: .nan", "o.yaml"); });
  EXPECT_NE(msg.find("finite"), std::string::npos) << msg;
}

TEST(AgentRegistry, MalformedYamlFileIsNamed) {
  const fs::path p = writeTemp("broken.yaml", "stop_radius: [1.0\n  stop_on: {\n");
  const std::string msg = errorOf([&] { AgentRegistry::builtin().resolveFile("oracle", p.string()); });
  EXPECT_NE(msg.find(p.string()), std::string::npos) << msg;
  EXPECT_NE(msg.find("not valid YAML"), std::string::npos) << msg;
}

TEST(AgentRegistry, NonMappingFileIsNamed) {
  const fs::path p = writeTemp("list.yaml", "- 1\n- 2\n");
  const std::string msg = errorOf([&] { AgentRegistry::builtin().resolveFile("oracle", p.string()); });
  EXPECT_NE(msg.find(p.string()), std::string::npos) << msg;
  EXPECT_NE(msg.find("mapping"), std::string::npos) << msg;
}

TEST(AgentRegistry, MissingFileIsNamed) {
  const std::string msg =
      errorOf([] { AgentRegistry::builtin().resolveFile("random", "/nonexistent/agent.yaml"); });
  EXPECT_NE(msg.find("/nonexistent/agent.yaml"), std::string::npos) << msg;
}

TEST(AgentRegistry, FileWithNestedAgentOptions) {
  const fs::path p = writeTemp("config.yaml", "agent: oracle\nagent_options:\n  stop_radius: 0.75\n");
  const AgentSpec spec = AgentRegistry::builtin().resolveFile("oracle", p.string());
  EXPECT_NE(spec.optionsYaml().find("stop_radius: 0.75"), std::string::npos) << spec.optionsYaml();
  const fs::path bad = writeTemp("config_bad.yaml", "agent_options:\n  bogus: 1\n");
  const std::string msg = errorOf([&] { AgentRegistry::builtin().resolveFile("oracle", bad.string()); });
  EXPECT_NE(msg.find(bad.string()), std::string::npos) << msg;
  EXPECT_NE(msg.find("bogus"), std::string::npos) << msg;
}

TEST(AgentRegistry, DuplicateNameRejected) {
  AgentRegistry r;
  AgentInfo a;
  a.name = "x";
  a.configure = [](AgentOptions&) { return statelessModel([] { return std::unique_ptr<Agent>(); }); };
  r.add(a);
  EXPECT_THROW(r.add(a), navbench::Error);
}

TEST(AgentRegistry, FamiliesMakeMembersOnceAndTakeEveryOption) {
  AgentRegistry r = AgentRegistry::builtin();
  int made = 0;
  r.addFamily("fam:", "fam:<name>", [&made](const std::string& name) {
    if (name.size() <= 4) fail("agent '{}': a family member needs a name after fam:", name);
    ++made;
    AgentInfo info;
    info.name = name;
    info.configure = [](AgentOptions& o) {
      const std::string all = o.takeAll();
      return statelessModel([] { return std::unique_ptr<Agent>(); });
    };
    return info;
  });
  const AgentInfo* a = r.find("fam:one");
  ASSERT_NE(a, nullptr);
  EXPECT_EQ(a->name, "fam:one");
  EXPECT_EQ(r.find("fam:one"), a);  // kept, not made again
  EXPECT_EQ(made, 1);
  EXPECT_EQ(r.find("other"), nullptr);
  EXPECT_THROW(r.find("fam:"), Error);
  // Every given option is taken (no unknown-key error) and resolved as given.
  const AgentSpec spec = r.resolve("fam:one", "speed: 3\nname: x\nlist: [1, 2]\n");
  EXPECT_NE(spec.optionsYaml().find("speed: 3"), std::string::npos);
  EXPECT_NE(spec.optionsYaml().find("name: x"), std::string::npos);
  try {
    r.resolve("nobody");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("fam:<name>"), std::string::npos) << e.what();
  }
}

TEST(RandomAgent, NeverStopsAndIsUniform) {
  auto agent = AgentRegistry::builtin().resolve("random").model()->newAgent();
  std::array<int, 4> counts{};
  for (uint64_t seed = 0; seed < 30; ++seed) {
    EpisodeStart start;
    start.seed = seed;
    agent->reset(start);
    for (int i = 0; i < 500; ++i) ++counts[static_cast<int>(agent->act({}))];
  }
  EXPECT_EQ(counts[static_cast<int>(sim::Action::Stop)], 0);
  // 15000 draws: each action 5000 +- 3 sigma (~173).
  for (sim::Action a : {sim::Action::MoveForward, sim::Action::TurnLeft, sim::Action::TurnRight}) {
    EXPECT_NEAR(counts[static_cast<int>(a)], 5000, 200) << sim::actionName(a);
  }
}

TEST(RandomAgent, SameSeedSameActions) {
  auto a = AgentRegistry::builtin().resolve("random").model()->newAgent();
  auto b = AgentRegistry::builtin().resolve("random").model()->newAgent();
  auto c = AgentRegistry::builtin().resolve("random", "seed: 7", "inline").model()->newAgent();
  EpisodeStart s;
  s.seed = 12345;
  a->reset(s);
  std::vector<sim::Action> first;
  for (int i = 0; i < 100; ++i) first.push_back(a->act({}));
  // Another instance, reset after unrelated episodes, repeats the sequence.
  EpisodeStart other;
  other.seed = 99;
  b->reset(other);
  for (int i = 0; i < 17; ++i) b->act({});
  b->reset(s);
  c->reset(s);
  int differs = 0;
  for (int i = 0; i < 100; ++i) {
    EXPECT_EQ(b->act({}), first[i]);
    differs += c->act({}) != first[i];
  }
  EXPECT_GT(differs, 20);  // the seed option changes the stream
}

TEST(OracleAgent, FollowsThenStopsInsideRadius) {
  auto agent = AgentRegistry::builtin().resolve("oracle").model()->newAgent();
  ScriptedInfo info;
  EpisodeStart s;
  s.privileged = &info;
  agent->reset(s);
  int forwards = 0;
  for (int i = 0; i < 100; ++i) {
    const sim::Action a = agent->act({});
    if (a == sim::Action::Stop) break;
    EXPECT_EQ(a, sim::Action::MoveForward);
    ++forwards;
    info.euclid -= 0.25;
  }
  // 3.0 -> 1.0 after 8 forward steps; 1.0 counts as inside (success is <= 1 m).
  EXPECT_EQ(forwards, 8);
  EXPECT_DOUBLE_EQ(info.euclid, 1.0);
}

TEST(OracleAgent, GeodesicModeUsesGeodesic) {
  auto agent = AgentRegistry::builtin().resolve("oracle", "stop_on: geodesic", "i").model()->newAgent();
  ScriptedInfo info;
  info.euclid = 0.5;  // behind a wall: close in a straight line, far to walk
  info.geo = 3.0;
  EpisodeStart s;
  s.privileged = &info;
  agent->reset(s);
  EXPECT_EQ(agent->act({}), sim::Action::MoveForward);
  info.geo = 0.9;
  EXPECT_EQ(agent->act({}), sim::Action::Stop);
}

TEST(OracleAgent, RequiresPrivilegedInfo) {
  auto agent = AgentRegistry::builtin().resolve("oracle").model()->newAgent();
  EXPECT_THROW(agent->reset(EpisodeStart{}), navbench::Error);
}

// ---- model and state ----

namespace {

/// A test agent whose model counts its loads and whose option names a file.
struct CountingModel : AgentModel {
  static inline std::atomic<int> loads{0};
  static inline std::atomic<int> batches{0};
  explicit CountingModel(std::string weights) : weights(std::move(weights)) { ++loads; }
  std::string weights;
  std::unique_ptr<Agent> newAgent() const override;
  void actBatch(const std::vector<Agent*>& agents, const std::vector<StepObservation>& obs,
                std::vector<sim::Action>& actions, std::vector<std::string>& errors) const override {
    ++batches;
    AgentModel::actBatch(agents, obs, actions, errors);
  }
};

struct CountingAgent : Agent {
  int acted = 0;
  void reset(const EpisodeStart&) override { acted = 0; }
  sim::Action act(const StepObservation&) override {
    if (++acted == 3) throw std::runtime_error("third step fails");
    return sim::Action::TurnLeft;
  }
};

std::unique_ptr<Agent> CountingModel::newAgent() const { return std::make_unique<CountingAgent>(); }

AgentRegistry countingRegistry() {
  AgentRegistry r;
  AgentInfo info;
  info.name = "counting";
  info.configure = [](AgentOptions& o) {
    const std::string weights = o.getModelFile("weights", "weights.bin");
    return ModelLoader([weights] { return std::make_shared<const CountingModel>(weights); });
  };
  r.add(info);
  return r;
}

}  // namespace

TEST(AgentModel, ResolvingLoadsNothingAndTheModelLoadsOnce) {
  const fs::path weights = writeTemp("model/weights.bin", "");
  std::ofstream(weights) << "0123456789";
  const fs::path config = writeTemp("model/agent.yaml", "weights: weights.bin\n");
  const AgentRegistry r = countingRegistry();
  const int before = CountingModel::loads;
  const AgentSpec spec = r.resolveFile("counting", config.string());
  EXPECT_EQ(CountingModel::loads, before);  // options checked, no model built
  // The path resolves against the config file's directory, made absolute.
  ASSERT_EQ(spec.modelFiles().size(), 1u);
  EXPECT_EQ(spec.modelFiles()[0], fs::weakly_canonical(weights).string());
  const auto m1 = spec.model();
  const AgentSpec copy = spec;
  EXPECT_EQ(copy.model().get(), m1.get());
  EXPECT_EQ(CountingModel::loads, before + 1);
  EXPECT_EQ(static_cast<const CountingModel&>(*m1).weights, spec.modelFiles()[0]);
}

TEST(AgentModel, MissingModelFileNamesConfigKeyAndPath) {
  const fs::path config = writeTemp("nomodel/agent.yaml", "weights: absent.bin\n");
  const std::string msg = errorOf([&] { countingRegistry().resolveFile("counting", config.string()); });
  EXPECT_NE(msg.find(config.string()), std::string::npos) << msg;
  EXPECT_NE(msg.find("'weights'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("absent.bin"), std::string::npos) << msg;
}

TEST(AgentModel, DefaultBatchAsksEachAgentAndReportsFailuresPerSlot) {
  CountingModel model("w");
  std::vector<std::unique_ptr<Agent>> owned;
  std::vector<Agent*> agents;
  for (int i = 0; i < 3; ++i) {
    owned.push_back(model.newAgent());
    agents.push_back(owned.back().get());
  }
  static_cast<CountingAgent*>(agents[1])->acted = 2;  // its next act is its third: throws
  std::vector<StepObservation> obs(3);
  std::vector<sim::Action> actions(3, sim::Action::Stop);
  std::vector<std::string> errors(3);
  model.actBatch(agents, obs, actions, errors);
  EXPECT_EQ(actions[0], sim::Action::TurnLeft);
  EXPECT_EQ(actions[2], sim::Action::TurnLeft);
  EXPECT_TRUE(errors[0].empty());
  EXPECT_EQ(errors[1], "third step fails");
  EXPECT_TRUE(errors[2].empty());
}
