#include "demos/Trajectory.h"

#include "core/AtomicFile.h"

#include "core/Error.h"
#include "core/Json.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

namespace navbench::demos {

namespace {

using json = nlohmann::json;

/// The action named by string field `f` ("demonstration 'PATH': field
/// 'decisions[3].actions[0]' is unknown action 'jump'").
sim::Action parseAction(const JsonField& f) {
  const std::string name = f.asString();
  for (sim::Action a : {sim::Action::MoveForward, sim::Action::TurnLeft, sim::Action::TurnRight, sim::Action::Stop})
    if (name == sim::actionName(a)) return a;
  f.fail("is unknown action '" + name + "'");
}

}  // namespace

const char* trajectoryKindName(TrajectoryKind kind) {
  return kind == TrajectoryKind::ShortestPath ? "shortest_path" : "exploration";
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

namespace {

// A position [x, y, z] as floats (the JSON holds doubles written from floats).
Eigen::Vector3f readPosition(const JsonField& p) {
  if (!p.isArray() || p.size() != 3) p.fail("needs 3 numbers");
  return Eigen::Vector3f(static_cast<float>(p.at(0).asDouble()), static_cast<float>(p.at(1).asDouble()),
                         static_cast<float>(p.at(2).asDouble()));
}

}  // namespace

Trajectory readTrajectory(const std::string& path) {
  const JsonDoc doc = readJsonFile(path);  // "PATH: no such file", "PATH: malformed JSON at byte B: ..."
  // Field errors read "demonstration 'PATH': field 'decisions[3].yaw' ...".
  const JsonField j = doc.root().renamed(fmt::format("demonstration '{}'", path));
  Trajectory t;
  const std::string kind = j.stringOr("kind", "exploration");
  if (kind == "shortest_path")
    t.kind = TrajectoryKind::ShortestPath;
  else if (kind != "exploration")
    fail("demonstration '{}': kind '{}' is not exploration or shortest_path", path, kind);
  if (const std::optional<JsonField> g = j.find("goal")) {
    TrajectoryGoal goal;
    goal.episode_id = g->at("episode_id").asString();
    goal.split = g->at("split").asString();
    goal.pose.position = readPosition(g->at("position"));
    goal.pose.yaw = static_cast<float>(g->at("yaw").asDouble());
    goal.length_shortest = g->at("length_shortest").asDouble();
    if (!goal.pose.isFinite() || !std::isfinite(goal.length_shortest))
      g->fail("has a non-finite pose or length_shortest");
    t.goal = goal;
  }
  if (t.kind == TrajectoryKind::ShortestPath && !t.goal)
    fail("demonstration '{}': a shortest_path trajectory needs a goal", path);
  t.scene_id = j.at("scene_id").asString();
  t.scene_hash = j.at("scene_hash").asString();
  t.seed = j.at("seed").asUint64();  // range-checked: a huge float is an error, not a wrap
  t.coverage = j.at("coverage").asDouble();
  for (const JsonField s : j.at("decisions")) {
    Decision d;
    d.pose.position = readPosition(s.at("position"));
    d.pose.yaw = static_cast<float>(s.at("yaw").asDouble());
    if (t.kind == TrajectoryKind::Exploration) {
      const JsonField click = s.at("click");
      if (!click.isArray() || click.size() != 2) click.fail("needs 2 numbers");
      d.click = {click.at(0).asDouble(), click.at(1).asDouble()};
    }
    const JsonField actions = s.at("actions");
    const JsonField collided = s.at("collided");
    if (!actions.isArray()) actions.failType("an array");
    if (!collided.isArray()) collided.failType("an array");
    if (actions.size() > 2 || collided.size() != actions.size())
      s.fail(fmt::format("has {} actions and {} collided flags (0-2 each, equal)", actions.size(), collided.size()));
    for (size_t k = 0; k < actions.size(); ++k) {
      d.actions.actions[k] = parseAction(actions.at(k));
      d.collided[k] = collided.at(k).asBool();
    }
    d.actions.count = static_cast<int>(actions.size());
    d.room = s.at("room").asString();
    if (!d.pose.isFinite() || !std::isfinite(d.click.u) || !std::isfinite(d.click.v))
      s.fail("has a non-finite pose or click");
    t.decisions.push_back(d);
  }
  return t;
}

}  // namespace navbench::demos
