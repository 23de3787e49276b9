#include "demos/Trajectory.h"

#include "core/Error.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace navbench::demos {

namespace {

using json = nlohmann::json;

sim::Action parseAction(const std::string& name, const std::string& path) {
  for (sim::Action a : {sim::Action::MoveForward, sim::Action::TurnLeft, sim::Action::TurnRight, sim::Action::Stop})
    if (name == sim::actionName(a)) return a;
  fail("demonstration '{}': unknown action '{}'", path, name);
}

}  // namespace

const char* trajectoryKindName(TrajectoryKind kind) {
  return kind == TrajectoryKind::ShortestPath ? "shortest_path" : "exploration";
}

void writeFileAtomic(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) fail("cannot write '{}'", tmp);
    out << text;
    out.flush();
    if (!out) fail("cannot write '{}'", tmp);
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) fail("cannot rename '{}' to '{}': {}", tmp, path, ec.message());
}

void writeTrajectory(const std::string& path, const Trajectory& t) {
  json j;
  const bool clicks = t.kind == TrajectoryKind::Exploration;
  if (!clicks) j["kind"] = trajectoryKindName(t.kind);
  if (t.goal) {
    const sim::Pose& g = t.goal->pose;
    j["goal"] = {{"episode_id", t.goal->episode_id},
                 {"split", t.goal->split},
                 {"position", {g.position.x(), g.position.y(), g.position.z()}},
                 {"yaw", g.yaw},
                 {"length_shortest", t.goal->length_shortest}};
  }
  j["scene_id"] = t.scene_id;
  j["scene_hash"] = t.scene_hash;
  j["seed"] = t.seed;
  j["coverage"] = t.coverage;
  json steps = json::array();
  for (const Decision& d : t.decisions) {
    json actions = json::array(), collided = json::array();
    for (int i = 0; i < d.actions.count; ++i) {
      actions.push_back(sim::actionName(d.actions[i]));
      collided.push_back(d.collided[static_cast<size_t>(i)]);
    }
    json step = {{"position", {d.pose.position.x(), d.pose.position.y(), d.pose.position.z()}}, {"yaw", d.pose.yaw}};
    if (clicks) step["click"] = {d.click.u, d.click.v};
    step["actions"] = actions;
    step["collided"] = collided;
    step["room"] = d.room;
    steps.push_back(std::move(step));
  }
  j["decisions"] = steps;
  writeFileAtomic(path, j.dump() + "\n");
}

Trajectory readTrajectory(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail("demonstration '{}' cannot be read", path);
  std::stringstream text;
  text << in.rdbuf();
  json j;
  try {
    j = json::parse(text.str());
  } catch (const json::exception& e) {
    fail("demonstration '{}' is not valid JSON: {}", path, e.what());
  }
  Trajectory t;
  std::string field = "kind";
  try {
    const std::string kind = j.value("kind", std::string("exploration"));
    if (kind == "shortest_path")
      t.kind = TrajectoryKind::ShortestPath;
    else if (kind != "exploration")
      fail("demonstration '{}': kind '{}' is not exploration or shortest_path", path, kind);
    if (j.contains("goal")) {
      field = "goal";
      const json& g = j.at("goal");
      TrajectoryGoal goal;
      goal.episode_id = g.at("episode_id").get<std::string>();
      goal.split = g.at("split").get<std::string>();
      const auto p = g.at("position").get<std::vector<float>>();
      if (p.size() != 3) fail("demonstration '{}': goal.position needs 3 numbers", path);
      goal.pose.position = Eigen::Vector3f(p[0], p[1], p[2]);
      goal.pose.yaw = g.at("yaw").get<float>();
      goal.length_shortest = g.at("length_shortest").get<double>();
      if (!goal.pose.isFinite() || !std::isfinite(goal.length_shortest))
        fail("demonstration '{}': goal has a non-finite pose or length_shortest", path);
      t.goal = goal;
    }
    if (t.kind == TrajectoryKind::ShortestPath && !t.goal)
      fail("demonstration '{}': a shortest_path trajectory needs a goal", path);
    field = "scene_id";
    t.scene_id = j.at("scene_id").get<std::string>();
    field = "scene_hash";
    t.scene_hash = j.at("scene_hash").get<std::string>();
    field = "seed";
    // A float converted to an integer is undefined beyond its range: integers only.
    if (!j.at("seed").is_number_unsigned()) fail("demonstration '{}': seed must be a non-negative integer", path);
    t.seed = j.at("seed").get<uint64_t>();
    field = "coverage";
    t.coverage = j.at("coverage").get<double>();
    const json& steps = j.at("decisions");
    for (size_t i = 0; i < steps.size(); ++i) {
      field = "decisions[" + std::to_string(i) + "]";
      const json& s = steps[i];
      Decision d;
      const auto p = s.at("position").get<std::vector<float>>();
      if (p.size() != 3) fail("demonstration '{}': {}.position needs 3 numbers", path, field);
      d.pose.position = Eigen::Vector3f(p[0], p[1], p[2]);
      d.pose.yaw = s.at("yaw").get<float>();
      if (t.kind == TrajectoryKind::Exploration) {
        const auto click = s.at("click").get<std::vector<double>>();
        if (click.size() != 2) fail("demonstration '{}': {}.click needs 2 numbers", path, field);
        d.click = {click[0], click[1]};
      }
      const auto actions = s.at("actions").get<std::vector<std::string>>();
      const auto collided = s.at("collided").get<std::vector<bool>>();
      if (actions.size() > 2 || collided.size() != actions.size())
        fail("demonstration '{}': {} has {} actions and {} collided flags (0-2 each, equal)", path, field,
             actions.size(), collided.size());
      for (size_t k = 0; k < actions.size(); ++k) {
        d.actions.actions[k] = parseAction(actions[k], path);
        d.collided[k] = collided[k];
      }
      d.actions.count = static_cast<int>(actions.size());
      d.room = s.at("room").get<std::string>();
      if (!d.pose.isFinite() || !std::isfinite(d.click.u) || !std::isfinite(d.click.v))
        fail("demonstration '{}': {} has a non-finite pose or click", path, field);
      t.decisions.push_back(d);
    }
  } catch (const json::exception& e) {
    fail("demonstration '{}': field '{}' is missing or malformed: {}", path, field, e.what());
  }
  return t;
}

}  // namespace navbench::demos
