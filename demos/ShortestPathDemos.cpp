#include "demos/ShortestPathDemos.h"

#include "core/Error.h"
#include "core/ParallelFor.h"
#include "nav/ShortestPathFollower.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <filesystem>

namespace navbench::demos {

namespace fs = std::filesystem;

ShortestPathPreset shortestPathPreset(const std::string& name) {
  auto every = [](int n) {
    episodes::SplitQuotas q;
    q.fill(n);
    return q;
  };
  if (name == "quick") return {"quick", every(2), 3};
  if (name == "cpu") return {"cpu", every(500), 0};
  if (name == "paper") return {"paper", every(834), 0};
  fail("unknown shortest-path demonstration preset '{}' (expected quick, cpu or paper)", name);
}

Trajectory walkEpisode(sim::Simulator& sim, const nav::Geodesic& geodesic, const episodes::Episode& episode,
                       const episodes::GeneratorConfig& config) {
  Trajectory t;
  t.kind = TrajectoryKind::ShortestPath;
  t.scene_id = episode.scene_id;
  TrajectoryGoal goal;
  goal.episode_id = episode.episode_id;
  goal.split = fmt::format("{}_{}", pathTypeName(episode.path_type), difficultyName(episode.difficulty));
  goal.pose = episode.goal.toPose();
  goal.length_shortest = episode.length_shortest;
  t.goal = goal;
  nav::ShortestPathFollower follower(geodesic, config.sim.forward_step, config.sim.turn_deg,
                                     config.follower_goal_radius);
  sim.reset(episode.start.toPose());
  // The generator's own cap: a walk that needs more is not an episode.
  for (int step = 0; step <= config.max_follower_steps; ++step) {
    Decision d;
    d.pose = sim.pose();
    const sim::Action a = follower.nextAction(d.pose, goal.pose.position);
    d.actions.actions[0] = a;
    d.actions.count = 1;
    if (a != sim::Action::Stop) d.collided[0] = sim.step(a).collided;
    t.decisions.push_back(d);
    if (a == sim::Action::Stop) return t;
  }
  fail("episode {} in '{}': the follower did not stop within {} actions", episode.episode_id, episode.scene_id,
       config.max_follower_steps);
}

DemoSummary generateShortestPathDemos(const std::vector<DemoScene>& all, const ShortestPathRequest& r) {
  const size_t n_scenes = beginSet(all, r.preset.scenes, r.out, "shortest-path episodes");
  const auto t0 = std::chrono::steady_clock::now();

  std::vector<episodes::GeneratorScene> scenes;
  std::map<std::string, const DemoScene*> by_id;
  for (size_t i = 0; i < n_scenes; ++i) {
    const DemoScene& s = all[i];
    scenes.push_back({s.id, s.scene, s.collision, std::make_shared<const nav::Geodesic>(s.space)});
    by_id[s.id] = &s;
  }
  episodes::GeneratorConfig config;
  config.quotas = r.preset.quotas;
  config.seed = r.seed;
  config.threads = r.threads;
  episodes::EpisodeGenerator generator(config);
  const std::vector<episodes::Episode> eps = generator.generate(scenes, [](int done, int total) {
    if (done == total || done % 100 == 0) std::fprintf(stderr, "navbench: demos: episodes %d/%d\n", done, total);
  });
  std::map<std::string, size_t> scene_index;
  for (size_t i = 0; i < scenes.size(); ++i) scene_index[scenes[i].scene_id] = i;

  std::vector<Trajectory> done(eps.size());
  parallelFor(eps.size(), r.threads, [&](size_t k) {
    const size_t si = scene_index.at(eps[k].scene_id);
    sim::SimulatorConfig motion = config.sim;
    motion.render = false;
    sim::Simulator sim(scenes[si].scene, scenes[si].collision, motion);
    Trajectory t = walkEpisode(sim, *scenes[si].geodesic, eps[k], config);
    t.scene_hash = by_id.at(eps[k].scene_id)->hash;
    t.seed = r.seed;
    writeTrajectory((fs::path(r.out) / fmt::format("trajectory_{:05d}.json", k)).string(), t);
    done[k] = std::move(t);
  });

  DemoSummary sum;
  sum.trajectories = static_cast<int>(done.size());
  nlohmann::ordered_json m;
  m["kind"] = trajectoryKindName(TrajectoryKind::ShortestPath);
  m["preset"] = r.preset.name;
  m["seed"] = r.seed;
  m["generator_version"] = 1;
  m["quotas"] = r.preset.quotas;
  int missing = 0;
  for (int s : generator.shortfall()) missing += s;
  m["shortfall"] = missing;
  std::vector<std::string> files;
  for (size_t k = 0; k < done.size(); ++k) {
    files.push_back(fmt::format("trajectory_{:05d}.json", k));
    sum.decisions += static_cast<long long>(done[k].decisions.size());
  }
  sum.actions = sum.decisions;
  finishSet(std::move(m), all, n_scenes, files, sum.decisions, sum.actions, r.out);
  sum.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return sum;
}

}  // namespace navbench::demos
