// The `feudalnav` registry entry (torch-free): its options, checked without
// loading anything.
#include "agents/feudalnav/FeudalNavAgent.h"

#include "core/Error.h"

#include <algorithm>
#include <cctype>
#include <map>
#include <string_view>

namespace navbench::feudalnav {

namespace {

// One option's values and the labels the paper's Table 2 prints for them.
struct Choice {
  const char* value;
  const char* label;
};
constexpr Choice kMpmChoices[] = {{"none", "-"}, {"C", "C"}, {"A", "A"}, {"H", "H"}};
constexpr Choice kWayNetChoices[] = {
    {"rgb", "RGB"}, {"rgbd", "RGBD"}, {"3rgbd", "3 RGBD"}, {"rgbd-m", "RGBD-M"}, {"3rgbd-m", "3 RGBD-M"}};
constexpr Choice kWorkerChoices[] = {{"det", "Det"}, {"cl", "Cl"}};

bool sameLetters(const std::string& a, const char* b) {
  const std::string_view v(b);
  return a.size() == v.size() && std::equal(a.begin(), a.end(), v.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) == std::tolower(static_cast<unsigned char>(y));
         });
}

template <std::size_t N>
void addLabel(const std::map<std::string, std::string>& options, const char* key, const char* column,
              const Choice (&choices)[N], std::map<std::string, std::string>& out) {
  const auto it = options.find(key);
  if (it == options.end()) return;
  std::string expected;
  for (const Choice& c : choices) {
    if (sameLetters(it->second, c.value)) {
      out[column] = c.label;
      return;
    }
    expected += (expected.empty() ? "" : ", ") + std::string(c.value);
  }
  fail("option {} '{}' is not one of {}", key, it->second, expected);
}

}  // namespace

std::map<std::string, std::string> feudalNavTableColumns(const std::map<std::string, std::string>& options) {
  std::map<std::string, std::string> out;
  addLabel(options, "mpm", "mpm", kMpmChoices, out);
  addLabel(options, "waynet", "waynet", kWayNetChoices, out);
  addLabel(options, "worker", "llw", kWorkerChoices, out);
  return out;
}

agents::AgentInfo describeFeudalNavAgent(
    std::function<std::shared_ptr<const agents::AgentModel>(const FeudalNavOptions&)> load, std::string default_model,
    FeudalNavVariant v) {
  agents::AgentInfo info;
  info.name = std::string("feudalnav") + (v.confirm ? "+confirm" : "") + (v.no_stop ? "+nostop" : "") +
              (v.pose_check ? "+posecheck" : "") + (v.oracle_stop ? "+oracle_stop" : "") +
              (v.oracle_waypoint ? "+oracle_waypoint" : "");
  info.summary = "FeudalNav: memory proxy map, WayNet, Det/Cl worker, keypoint goal stop (trained, no pose)";
  info.privileged = v.oracle_stop || v.oracle_waypoint;
  if (v.confirm) info.summary += "; a stop confirmed at the next check (not in the paper)";
  if (v.no_stop) info.summary += "; never stops (rollouts for goal calibration)";
  if (v.pose_check) info.summary += "; a stop confirmed by the goal's estimated pose (not in the paper)";
  if (v.oracle_stop) info.summary += "; oracle stop (privileged)";
  if (v.oracle_waypoint) info.summary += "; oracle waypoints on the geodesic (privileged)";
  info.sensors = {true, true};
  info.default_model = default_model;
  info.model_kind = "feudalnav";
  info.table_columns = feudalNavTableColumns;
  info.configure = [load, default_model, v](agents::AgentOptions& o) {
    FeudalNavOptions f;
    f.oracle_stop = v.oracle_stop;
    f.oracle_waypoint = v.oracle_waypoint;
    f.confirm = v.confirm;
    f.no_stop = v.no_stop;
    f.pose_check = v.pose_check;
    f.model = o.getModelFile("model", default_model);
    f.map = parseMapChoice(o.getChoice("mpm", "H", {"none", "H", "C", "A"}));
    f.waynet = parseWayNetInput(o.getChoice("waynet", "rgbd-m", {"rgb", "rgbd", "3rgbd", "rgbd-m", "3rgbd-m"}));
    f.worker = parseWorker(o.getChoice("worker", "cl", {"det", "cl"}));
    f.torch_threads = static_cast<int>(o.getInt("torch_threads", f.torch_threads));
    f.goal_every = static_cast<int>(o.getInt("goal_every", f.goal_every));
    if (f.goal_every < 1) fail("{}: option 'goal_every' must be at least 1, got {}", o.source(), f.goal_every);
    f.max_turns = static_cast<int>(o.getInt("max_turns", f.max_turns));
    if (f.max_turns < 0) fail("{}: option 'max_turns' must be >= 0, got {}", o.source(), f.max_turns);
    f.no_reversal = o.getBool("no_reversal", f.no_reversal);
    if (f.torch_threads < 1) fail("{}: option 'torch_threads' must be at least 1, got {}", o.source(), f.torch_threads);
    if (wayNetUsesMap(f.waynet) != f.map.has_value())
      fail("{}: waynet '{}' {} a map, but mpm is '{}'", o.source(), wayNetInputName(f.waynet),
           wayNetUsesMap(f.waynet) ? "reads" : "reads no", mapChoiceName(f.map));
    return agents::ModelLoader([load, f] { return load(f); });
  };
  return info;
}

}  // namespace navbench::feudalnav
