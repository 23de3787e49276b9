// The `feudalnav` registry entry (torch-free): its options, checked without
// loading anything.
#include "agents/feudalnav/FeudalNavAgent.h"

#include "core/Error.h"

namespace navbench::feudalnav {

agents::AgentInfo describeFeudalNavAgent(
    std::function<std::shared_ptr<const agents::AgentModel>(const FeudalNavOptions&)> load, std::string default_model) {
  agents::AgentInfo info;
  info.name = "feudalnav";
  info.summary = "FeudalNav: memory proxy map, WayNet, Det/Cl worker, keypoint goal stop (trained, no pose)";
  info.sensors = {true, true};
  info.configure = [load, default_model](agents::AgentOptions& o) {
    FeudalNavOptions f;
    f.model = o.getModelFile("model", default_model);
    f.map = parseMapChoice(o.getChoice("mpm", "H", {"none", "H", "C", "A"}));
    f.waynet = parseWayNetInput(o.getChoice("waynet", "rgbd-m", {"rgb", "rgbd", "3rgbd", "rgbd-m", "3rgbd-m"}));
    f.worker = parseWorker(o.getChoice("worker", "cl", {"det", "cl"}));
    f.torch_threads = static_cast<int>(o.getInt("torch_threads", 1));
    f.goal_every = static_cast<int>(o.getInt("goal_every", 2));
    if (f.goal_every < 1) fail("{}: option 'goal_every' must be at least 1, got {}", o.source(), f.goal_every);
    f.max_turns = static_cast<int>(o.getInt("max_turns", 0));
    if (f.max_turns < 0) fail("{}: option 'max_turns' must be >= 0, got {}", o.source(), f.max_turns);
    f.no_reversal = o.getBool("no_reversal", true);
    if (f.torch_threads < 1) fail("{}: option 'torch_threads' must be at least 1, got {}", o.source(), f.torch_threads);
    if (wayNetUsesMap(f.waynet) != f.map.has_value())
      fail("{}: waynet '{}' {} a map, but mpm is '{}'", o.source(), wayNetInputName(f.waynet),
           wayNetUsesMap(f.waynet) ? "reads" : "reads no", mapChoiceName(f.map));
    return agents::ModelLoader([load, f] { return load(f); });
  };
  return info;
}

}  // namespace navbench::feudalnav
