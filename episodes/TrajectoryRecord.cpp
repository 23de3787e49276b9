#include "episodes/TrajectoryRecord.h"

#include "core/Json.h"

#include <nlohmann/json.hpp>

namespace navbench::episodes {

namespace {

nlohmann::ordered_json position(const Eigen::Vector3f& p) { return {p.x(), p.y(), p.z()}; }

sim::Pose poseOf(const JsonField& at) {
  const JsonField p = at.at("position");
  if (!p.isArray() || p.size() != 3) p.fail("is not [x, y, z]");
  sim::Pose pose;
  pose.position = {static_cast<float>(p.at(0).asDouble()), static_cast<float>(p.at(1).asDouble()),
                   static_cast<float>(p.at(2).asDouble())};
  pose.yaw = sim::degToRad(static_cast<float>(at.at("yaw_deg").asDouble()));
  return pose;
}

}  // namespace

std::string trajectoryJson(const Episode& ep, const std::string& agent, const std::vector<TrajectoryStep>& steps) {
  nlohmann::ordered_json j;
  j["episode_id"] = ep.episode_id;
  j["scene_id"] = ep.scene_id;
  j["path_type"] = pathTypeName(ep.path_type);
  j["difficulty"] = difficultyName(ep.difficulty);
  j["agent"] = agent;
  const sim::Pose goal = ep.goal.toPose();
  j["goal"] = {{"position", position(goal.position)}, {"yaw_deg", sim::radToDeg(goal.yaw)}};
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (size_t i = 0; i < steps.size(); ++i) {
    const TrajectoryStep& s = steps[i];
    nlohmann::ordered_json step;
    step["step"] = i;
    step["position"] = position(s.pose.position);
    step["yaw_deg"] = sim::radToDeg(s.pose.yaw);
    step["action"] = s.has_action ? nlohmann::ordered_json(sim::actionName(s.action)) : nlohmann::ordered_json();
    step["collided"] = s.collided;
    list.push_back(std::move(step));
  }
  j["steps"] = std::move(list);
  return j.dump() + "\n";
}

RecordedTrajectory readTrajectoryJson(const std::string& path) {
  const JsonDoc doc = readJsonFile(path);
  const JsonField root = doc.root();
  RecordedTrajectory t;
  t.scene_id = root.at("scene_id").asString();
  t.goal = poseOf(root.at("goal"));
  const JsonField steps = root.at("steps");
  if (!steps.isArray() || steps.size() == 0) steps.fail("is not a non-empty list");
  for (size_t k = 0; k < steps.size(); ++k) t.poses.push_back(poseOf(steps.at(k)));
  return t;
}

}  // namespace navbench::episodes
