#include "agents/AgentRegistry.h"

#include "core/Error.h"

#include <gtest/gtest.h>

#include <array>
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
  EXPECT_DOUBLE_EQ(spec.options()["stop_radius"].as<double>(), 1.0);
  EXPECT_EQ(spec.options()["stop_on"].as<std::string>(), "euclidean");
  EXPECT_TRUE(spec.create()->privileged());
}

TEST(AgentRegistry, ResolvedOptionsRoundTripThroughYaml) {
  YAML::Node cfg = YAML::Load("stop_radius: 0.5\nstop_on: geodesic\n");
  const AgentSpec spec = AgentRegistry::builtin().resolve("oracle", cfg, "inline");
  YAML::Emitter out;
  out << spec.options();
  const AgentSpec again = AgentRegistry::builtin().resolve("oracle", YAML::Load(out.c_str()), "again");
  EXPECT_DOUBLE_EQ(again.options()["stop_radius"].as<double>(), 0.5);
  EXPECT_EQ(again.options()["stop_on"].as<std::string>(), "geodesic");
}

TEST(AgentRegistry, UnknownKeyIsNamed) {
  const std::string msg = errorOf([] {
    AgentRegistry::builtin().resolve("oracle", YAML::Load("stop_radus: 0.5"), "my.yaml");
  });
  EXPECT_NE(msg.find("my.yaml"), std::string::npos) << msg;
  EXPECT_NE(msg.find("stop_radus"), std::string::npos) << msg;
  EXPECT_NE(msg.find("stop_radius"), std::string::npos) << msg;  // the known keys
}

TEST(AgentRegistry, BadTypeIsNamed) {
  std::string msg = errorOf([] {
    AgentRegistry::builtin().resolve("oracle", YAML::Load("stop_radius: far"), "my.yaml");
  });
  EXPECT_NE(msg.find("my.yaml"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'stop_radius' must be a number"), std::string::npos) << msg;
  msg = errorOf([] { AgentRegistry::builtin().resolve("random", YAML::Load("seed: 1.5"), "r.yaml"); });
  EXPECT_NE(msg.find("'seed' must be an integer"), std::string::npos) << msg;
  msg = errorOf([] { AgentRegistry::builtin().resolve("oracle", YAML::Load("stop_on: gps"), "o.yaml"); });
  EXPECT_NE(msg.find("stop_on"), std::string::npos) << msg;
  EXPECT_NE(msg.find("gps"), std::string::npos) << msg;
  msg = errorOf([] { AgentRegistry::builtin().resolve("oracle", YAML::Load("stop_radius: -1"), "o.yaml"); });
  EXPECT_NE(msg.find("stop_radius"), std::string::npos) << msg;
  msg = errorOf([] { AgentRegistry::builtin().resolve("oracle", YAML::Load("stop_radius: .nan"), "o.yaml"); });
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
  EXPECT_DOUBLE_EQ(spec.options()["stop_radius"].as<double>(), 0.75);
  const fs::path bad = writeTemp("config_bad.yaml", "agent_options:\n  bogus: 1\n");
  const std::string msg = errorOf([&] { AgentRegistry::builtin().resolveFile("oracle", bad.string()); });
  EXPECT_NE(msg.find(bad.string()), std::string::npos) << msg;
  EXPECT_NE(msg.find("bogus"), std::string::npos) << msg;
}

TEST(AgentRegistry, DuplicateNameRejected) {
  AgentRegistry r;
  AgentInfo a{"x", "", false, [](AgentOptions&) -> std::unique_ptr<Agent> { return nullptr; }, {}};
  r.add(a);
  EXPECT_THROW(r.add(a), navbench::Error);
}

TEST(RandomAgent, NeverStopsAndIsUniform) {
  auto agent = AgentRegistry::builtin().resolve("random").create();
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
  auto a = AgentRegistry::builtin().resolve("random").create();
  auto b = AgentRegistry::builtin().resolve("random").create();
  auto c = AgentRegistry::builtin().resolve("random", YAML::Load("seed: 7"), "inline").create();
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
  auto agent = AgentRegistry::builtin().resolve("oracle").create();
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
  auto agent = AgentRegistry::builtin().resolve("oracle", YAML::Load("stop_on: geodesic"), "i").create();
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
  auto agent = AgentRegistry::builtin().resolve("oracle").create();
  EXPECT_THROW(agent->reset(EpisodeStart{}), navbench::Error);
}
