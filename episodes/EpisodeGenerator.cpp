#include "episodes/EpisodeGenerator.h"

#include "episodes/Dataset.h"
#include "core/ParallelFor.h"
#include "core/SeededRng.h"

#include "nav/ShortestPathFollower.h"
#include "core/Error.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <functional>
#include <mutex>

#include <nlohmann/json.hpp>

namespace navbench::episodes {

namespace {

Episode makeEpisode(const std::string& scene_id, const sim::Pose& start, const sim::Pose& goal,
                    float geodesic, Split split) {
  Episode e;
  e.scene_id = scene_id;
  // float -> double is exact, so a reader gets back the very floats we used.
  e.start = StoredPose::fromPose(start);
  e.goal = StoredPose::fromPose(goal);
  e.length_shortest = geodesic;
  e.path_type = split.path_type;
  e.difficulty = split.difficulty;
  return e;
}

/// Which difficulties a geodesic length anywhere in [lo, hi] may fall into.
std::array<bool, 3> difficultiesIn(double lo, double hi, const ClassificationRules& rules) {
  std::array<bool, 3> out{false, false, false};
  for (double g : {lo, hi, rules.min_geodesic, rules.medium_from, rules.hard_from, rules.max_geodesic}) {
    if (g < lo || g > hi) continue;
    if (auto d = difficultyFor(g, rules)) out[static_cast<int>(*d)] = true;
  }
  // Interior points between the probes fall into the same bins as the probes.
  return out;
}

}  // namespace

SplitQuotas presetQuotas(const std::string& preset) {
  if (preset == "paper") return {1000, 1000, 806, 1000, 1000, 1000};
  if (preset == "medium") return {100, 100, 100, 100, 100, 100};
  if (preset == "quick") return {10, 10, 10, 10, 10, 10};
  fail("unknown episode preset '{}' (expected paper, medium or quick)", preset);
}

EpisodeGenerator::EpisodeGenerator(GeneratorConfig config) : config_(std::move(config)) {
  config_.sim.render = false;
}

std::optional<PathSample> EpisodeGenerator::samplePath(const GeneratorScene& scene,
                                                       sim::Simulator& sim, std::mt19937_64& rng,
                                                       const std::array<bool, 6>* wanted) const {
  const nav::Geodesic& geodesic = *scene.geodesic;
  const nav::NavigableSpace& nav = geodesic.space();
  const ClassificationRules& rules = config_.rules;

  // NRNS's get_next_point: the first goal draw that meets every constraint.
  const Eigen::Vector3f start = nav.sample(rng, config_.min_island_radius);
  const int start_island = nav.islandOf(start);
  std::optional<Eigen::Vector3f> target;
  float target_geodesic = 0.0f;
  for (int i = 0; i < config_.goal_draws_per_start && !target; ++i) {
    const Eigen::Vector3f b = nav.sample(rng, config_.min_island_radius);
    if (b == start) continue;
    if (std::fabs(b.y() - start.y()) > config_.max_height_difference) continue;
    // Cheap rejections first; they reject nothing the geodesic would accept.
    if (nav.islandOf(b) != start_island) continue;
    if ((b - start).norm() > rules.max_geodesic) continue;
    const float g = geodesic.distance(start, b);
    if (!std::isfinite(g) || g < rules.min_geodesic || g > rules.max_geodesic) continue;
    target = b;
    target_geodesic = g;
  }
  const double yaw = uniform01(rng) * 2.0 * M_PI;  // drawn even when unused: same stream
  if (!target) return std::nullopt;

  if (wanted) {
    // The follower ends within half a step of the target; the easy start is
    // at most easy_start_actions steps nearer. Skip runs that cannot help.
    const double slack = 0.5 * config_.sim.forward_step + 0.1;
    const auto start_d = difficultiesIn(target_geodesic - slack, target_geodesic + slack, rules);
    const auto easy_d = difficultiesIn(
        target_geodesic - config_.easy_start_actions * config_.sim.forward_step - slack,
        target_geodesic + slack, rules);
    bool useful = false;
    for (int d = 0; d < 3; ++d) {
      useful |= start_d[d] && ((*wanted)[d] || (*wanted)[3 + d]);
      useful |= easy_d[d] && (*wanted)[d];
    }
    if (!useful) return std::nullopt;
  }

  PathSample out;
  out.start.position = start;
  out.start.yaw = sim::wrapAngle(static_cast<float>(yaw));
  out.target = *target;

  // NRNS's get_action_shortest_path: drive the follower through the simulator.
  nav::ShortestPathFollower follower(geodesic, sim.config().forward_step, sim.config().turn_deg,
                                config_.follower_goal_radius);
  sim.reset(out.start);
  sim::Pose pose = sim.pose();
  sim::Action action = follower.nextAction(pose, *target);
  while (action != sim::Action::Stop && out.steps < config_.max_follower_steps) {
    sim.step(action);
    ++out.steps;
    pose = sim.pose();
    if (out.steps == config_.easy_start_actions) out.easy_start = pose;
    action = follower.nextAction(pose, *target);
  }
  if (action != sim::Action::Stop || follower.status() != nav::FollowerStatus::Arrived) return std::nullopt;
  out.goal = pose;
  // The goal image is taken where the agent stands: it must be navigable.
  if (!nav.isNavigable(out.goal.position)) return std::nullopt;

  // NRNS's source loop: the easy start (kept only if straight), then the start.
  const std::optional<sim::Pose> sources[2] = {out.easy_start, out.start};
  for (int k = 0; k < 2; ++k) {
    if (!sources[k]) continue;
    const sim::Pose& src = *sources[k];
    if (k == 0 && !nav.isNavigable(src.position)) continue;
    const float g = geodesic.distance(src.position, out.goal.position);
    const auto difficulty = difficultyFor(g, rules);
    if (!difficulty) continue;
    const double euclid = (src.position - out.goal.position).cast<double>().norm();
    const double ratio = distanceRatio(g, euclid);
    const double heading = headingDifferenceDeg(src.yaw, out.goal.yaw);
    const PathType type = pathTypeFor(ratio, heading, rules);
    if (k == 0 && type != PathType::Straight) continue;
    Episode e = makeEpisode(scene.scene_id, src, out.goal, g, {type, *difficulty});
    if (k == 1 && out.easy_start) e.easy_start = StoredPose::fromPose(*out.easy_start);
    out.episodes.push_back(std::move(e));
  }
  return out;
}

namespace {

/// Per-scene generation state: its random stream, what it has accepted, and
/// spare episodes for splits it had already filled.
struct SceneState {
  std::mt19937_64 rng;
  std::array<int, 6> target{};
  std::array<std::vector<Episode>, 6> accepted;
  std::array<std::vector<Episode>, 6> reserve;
  std::array<bool, 6> incapable{};  // gave up on this split here
  int fruitless = 0;
};

/// What other ranks need of a scene's state after a pass: its episodes (in
/// the dataset's JSON, whose doubles read back exactly) and the splits it gave
/// up on. Its random stream stays with its own rank, the only one to run it.
nlohmann::json sceneResults(size_t s, const SceneState& st) {
  const auto list = [](std::vector<Episode> eps) {  // ids are given at assembly; the reader wants some
    for (size_t i = 0; i < eps.size(); ++i) eps[i].episode_id = std::to_string(i);
    return nlohmann::json::parse(episodesToJson(eps));
  };
  nlohmann::json j;
  j["scene"] = s;
  for (int k = 0; k < 6; ++k) {
    j["accepted"].push_back(list(st.accepted[k]));
    j["reserve"].push_back(list(st.reserve[k]));
    j["incapable"].push_back(st.incapable[k]);
  }
  return j;
}

void takeSceneResults(const nlohmann::json& j, SceneState& st) {
  const auto list = [](const nlohmann::json& l, int k) {
    std::vector<Episode> eps = episodesFromJson(l.dump(), "a rank's scene results", kAllSplits[k]);
    for (Episode& e : eps) e.episode_id.clear();
    return eps;
  };
  for (int k = 0; k < 6; ++k) {
    st.accepted[k] = list(j.at("accepted").at(k), k);
    st.reserve[k] = list(j.at("reserve").at(k), k);
    st.incapable[k] = j.at("incapable").at(k).get<bool>();
  }
}

/// Each scene's random stream and its share of every split: an even spread,
/// the scenes that get one extra rotating with the split.
std::vector<SceneState> initialStates(int n, uint64_t seed, const SplitQuotas& quotas) {
  std::vector<SceneState> states(static_cast<size_t>(n));
  for (int s = 0; s < n; ++s) {
    states[s].rng.seed(mixSeed(seed ^ mixSeed(0x6e617662656e6368ull + static_cast<uint64_t>(s))));
    for (int k = 0; k < 6; ++k) {
      const int q = std::max(quotas[k], 0);
      states[s].target[k] = q / n + (((s + k) % n) < q % n ? 1 : 0);
    }
  }
  return states;
}

/// Runs one scene until it meets its targets or gives up on what is left;
/// `accepted` is called once per episode it accepts.
void runScene(const EpisodeGenerator& gen, const GeneratorScene& scene, SceneState& st,
              const std::function<void()>& accepted) {
  const GeneratorConfig& config = gen.config();
  sim::Simulator sim(scene.scene, scene.collision, config.sim);
  st.fruitless = 0;
  // A home without a big enough island cannot host any episode.
  bool has_island = false;
  for (const nav::Island& island : scene.geodesic->space().islands()) has_island |= island.radius >= config.min_island_radius;
  if (!has_island) {
    st.incapable.fill(true);
    return;
  }
  while (true) {
    std::array<bool, 6> wanted{};
    bool any = false;
    for (int k = 0; k < 6; ++k) {
      wanted[k] = static_cast<int>(st.accepted[k].size()) < st.target[k];
      any |= wanted[k];
    }
    if (!any) return;
    if (st.fruitless >= config.max_fruitless_starts) {
      for (int k = 0; k < 6; ++k) st.incapable[k] |= wanted[k];
      return;
    }
    ++st.fruitless;
    const auto sample = gen.samplePath(scene, sim, st.rng, &wanted);
    if (!sample) continue;
    for (const Episode& e : sample->episodes) {
      const int k = e.split().index();
      if (static_cast<int>(st.accepted[k].size()) < st.target[k]) {
        st.accepted[k].push_back(e);
        st.fruitless = 0;
        accepted();
      } else if (st.reserve[k].size() < st.accepted[k].size()) {
        st.reserve[k].push_back(e);
      }
    }
  }
}

/// Every rank takes the other ranks' results of the scenes they ran (`mine`: this rank's).
void exchangeResults(const std::vector<int>& mine, std::vector<SceneState>& states, const GeneratorShard& shard) {
  nlohmann::json results = nlohmann::json::array();
  for (int s : mine) results.push_back(sceneResults(static_cast<size_t>(s), states[s]));
  const std::vector<std::string> all = shard.all_gather(results.dump());
  for (int r = 0; r < static_cast<int>(all.size()); ++r) {
    if (r == shard.rank) continue;
    for (const nlohmann::json& j : nlohmann::json::parse(all[r])) {
      const size_t s = j.at("scene").get<size_t>();
      NAVBENCH_ASSERT(s < states.size() && !shard.owns(s));
      takeSceneResults(j, states[s]);
    }
  }
}

/// Moves spares into the splits still short, one scene at a time in scene
/// order, round robin; the episodes still missing per split.
std::array<int, 6> takeSpares(std::vector<SceneState>& states, const SplitQuotas& quotas, std::atomic<int>& done) {
  std::array<int, 6> deficit{};
  for (int k = 0; k < 6; ++k) {
    int have = 0;
    for (const auto& st : states) have += static_cast<int>(st.accepted[k].size());
    deficit[k] = std::max(quotas[k], 0) - have;
    for (bool moved = true; deficit[k] > 0 && moved;) {
      moved = false;
      for (auto& st : states) {
        if (deficit[k] == 0) break;
        if (st.reserve[k].empty()) continue;
        st.accepted[k].push_back(st.reserve[k].front());
        st.reserve[k].erase(st.reserve[k].begin());
        --deficit[k];
        moved = true;
        done.fetch_add(1);
      }
    }
  }
  return deficit;
}

/// Spreads each split's deficit over the scenes still able to produce it
/// (raising their targets); the scenes to run again, in order.
std::vector<int> retarget(std::vector<SceneState>& states, const std::array<int, 6>& deficit) {
  const int n = static_cast<int>(states.size());
  std::vector<int> rerun;
  for (int k = 0; k < 6; ++k) {
    if (deficit[k] <= 0) continue;
    std::vector<int> capable;
    for (int s = 0; s < n; ++s)
      if (!states[s].incapable[k]) capable.push_back(s);
    const int m = static_cast<int>(capable.size());
    for (int i = 0; i < m; ++i) {
      const int s = capable[i];
      states[s].target[k] =
          static_cast<int>(states[s].accepted[k].size()) + deficit[k] / m + (i < deficit[k] % m ? 1 : 0);
      if (std::find(rerun.begin(), rerun.end(), s) == rerun.end()) rerun.push_back(s);
    }
  }
  std::sort(rerun.begin(), rerun.end());
  return rerun;
}

/// The datasets in NRNS's order: per split file, scene by scene; ids number
/// the episodes of a file from 0 as generate_test_instances.py does.
std::vector<Episode> assemble(const std::vector<GeneratorScene>& scenes, const std::vector<SceneState>& states,
                              const SplitQuotas& quotas, SplitQuotas& shortfall) {
  std::vector<Episode> out;
  for (int k = 0; k < 6; ++k) {
    int have = 0;
    for (size_t s = 0; s < scenes.size(); ++s) {
      const std::string stem = std::filesystem::path(scenes[s].scene_id).stem().string();
      for (Episode e : states[s].accepted[k]) {
        if (have >= quotas[k]) break;
        e.episode_id = stem + "_" + std::to_string(have++);
        out.push_back(std::move(e));
      }
    }
    shortfall[k] = std::max(quotas[k] - have, 0);
  }
  return out;
}

}  // namespace

std::vector<Episode> EpisodeGenerator::generate(const std::vector<GeneratorScene>& scenes,
                                                const GeneratorProgress& progress, const GeneratorShard& shard) {
  if (scenes.empty()) fail("episode generation needs at least one scene");
  NAVBENCH_ASSERT(shard.ranks >= 1 && shard.rank >= 0 && shard.rank < shard.ranks &&
                  (shard.ranks == 1 || shard.all_gather));
  for (size_t s = 0; s < scenes.size(); ++s) {
    NAVBENCH_ASSERT(!shard.owns(s) || (scenes[s].scene && scenes[s].collision && scenes[s].geodesic));
  }
  const int n = static_cast<int>(scenes.size());
  const SplitQuotas& quotas = config_.quotas;
  int total = 0;
  for (int q : quotas) total += std::max(q, 0);
  std::vector<SceneState> states = initialStates(n, config_.seed, quotas);

  std::atomic<int> done{0};
  std::mutex progress_mutex;
  auto report = [&]() {
    if (!progress) return;
    std::lock_guard<std::mutex> lock(progress_mutex);
    progress(done.load(), total);
  };
  // A pass over `which`: this rank runs the scenes it owns, then every rank
  // takes the others' results.
  auto runAll = [&](const std::vector<int>& which) {
    std::vector<int> mine;
    for (int s : which)
      if (shard.owns(static_cast<size_t>(s))) mine.push_back(s);
    parallelFor(mine.size(), config_.threads, [&](size_t i) {
      runScene(*this, scenes[mine[i]], states[mine[i]], [&] {
        done.fetch_add(1);
        report();
      });
    });
    if (shard.ranks > 1) exchangeResults(mine, states, shard);
  };

  std::vector<int> all(static_cast<size_t>(n));
  for (int s = 0; s < n; ++s) all[s] = s;
  runAll(all);
  // Fill what some scenes could not give: spares first, then more draws in
  // the scenes still able to produce the split. Every decision depends only
  // on per-scene results, so the outcome does not depend on thread timing.
  for (int round = 0; round < 8; ++round) {
    const std::array<int, 6> deficit = takeSpares(states, quotas, done);
    report();
    if (std::none_of(deficit.begin(), deficit.end(), [](int d) { return d > 0; })) break;
    const std::vector<int> rerun = retarget(states, deficit);
    if (rerun.empty()) break;
    runAll(rerun);
  }
  return assemble(scenes, states, quotas, shortfall_);
}

std::string checkProtocol(const Episode& e, const nav::Geodesic& geodesic, const GeneratorConfig& config) {
  const nav::NavigableSpace& nav = geodesic.space();
  const sim::Pose start = e.start.toPose();
  const sim::Pose goal = e.goal.toPose();
  if (!nav.isNavigable(start.position)) return "start is not navigable";
  if (!nav.isNavigable(goal.position)) return "goal is not navigable";
  if (nav.islandRadius(start.position) < config.min_island_radius) {
    return fmt::format("start island radius {:.2f} m < {}", nav.islandRadius(start.position),
                       config.min_island_radius);
  }
  if (nav.islandRadius(goal.position) < config.min_island_radius) {
    return fmt::format("goal island radius {:.2f} m < {}", nav.islandRadius(goal.position),
                       config.min_island_radius);
  }
  // The sampled points satisfy the height limit; the follower may end up to
  // max_climb off the sampled goal's height on a ramp, no more.
  const float dy = std::fabs(start.position.y() - goal.position.y());
  if (dy > config.max_height_difference + config.sim.agent.max_climb) {
    return fmt::format("height difference {:.3f} m > {}", dy, config.max_height_difference);
  }
  const float g = geodesic.distance(start.position, goal.position);
  if (!std::isfinite(g)) return "goal unreachable from start";
  if (std::fabs(g - e.length_shortest) > 0.01) {
    return fmt::format("length_shortest {:.4f} m but geodesic is {:.4f} m", e.length_shortest, g);
  }
  const auto difficulty = difficultyFor(e.length_shortest, config.rules);
  if (!difficulty) return fmt::format("length_shortest {:.3f} m outside [1.5, 10]", e.length_shortest);
  if (*difficulty != e.difficulty) {
    return fmt::format("difficulty {} but length {:.3f} m says {}", difficultyName(e.difficulty),
                       e.length_shortest, difficultyName(*difficulty));
  }
  const PathType type =
      pathTypeFor(distanceRatio(e.length_shortest, e.euclideanDistance()), e.headingDifferenceDeg(), config.rules);
  if (type != e.path_type) {
    return fmt::format("path type {} but ratio {:.3f} and heading change {:.1f} deg say {}",
                       pathTypeName(e.path_type), distanceRatio(e.length_shortest, e.euclideanDistance()),
                       e.headingDifferenceDeg(), pathTypeName(type));
  }
  return "";
}

}  // namespace navbench::episodes
