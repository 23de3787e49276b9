#include "eval/TrajectoryLog.h"

#include "eval/TrajectoryPicture.h"

#include <nlohmann/json.hpp>

#include <filesystem>

namespace navbench::eval {

namespace {

nlohmann::ordered_json position(const Eigen::Vector3f& p) { return {p.x(), p.y(), p.z()}; }

}  // namespace

std::string trajectoryJson(const episodes::Episode& ep, const std::string& agent,
                           const std::vector<TrajectoryStep>& steps) {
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

std::string trajectoryDataPath(const std::string& dir, const episodes::Episode& episode) {
  return std::filesystem::path(trajectoryPicturePath(dir, episode)).replace_extension(".json").string();
}

}  // namespace navbench::eval
