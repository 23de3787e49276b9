#include "eval/Evaluator.h"

#include "eval/EpisodeProtocol.h"
#include "eval/SceneCache.h"
#include "core/AtomicFile.h"
#include "eval/TrajectoryLog.h"
#include "episodes/TrajectoryRecord.h"
#include "eval/TrajectoryPicture.h"
#include "nav/ShortestPathFollower.h"
#include "metrics/Spl.h"
#include "core/Error.h"
#include "core/GracefulStop.h"
#include "core/Hash.h"
#include "core/ParallelFor.h"
#include "core/SeededRng.h"
#include "core/ThreadBudget.h"
#include "sim/ImageIO.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <filesystem>
#include <mutex>
#include <numeric>
#include <optional>

namespace navbench::eval {

namespace {

using Clock = std::chrono::steady_clock;

/// Ground truth for privileged agents, answered on the episode's geodesic and
/// the simulator's true pose.
class EpisodePrivileged final : public agents::PrivilegedInfo {
 public:
  EpisodePrivileged(const sim::Simulator& sim, const EpisodeProtocol& run, const nav::Geodesic& geodesic,
                    const episodes::Episode& episode, float forward_step, float turn_deg)
      : sim_(sim),
        run_(run),
        geodesic_(geodesic),
        goal_(episode.goal.toPose().position),
        follower_(geodesic, forward_step, turn_deg) {}

  double geodesicToGoal() override { return geodesic_.distance(sim_.pose().position, goal_); }
  double euclideanToGoal() override { return run_.distanceToGoal(); }  // exactly what success measures
  sim::Action shortestPathAction() override { return follower_.nextAction(sim_.pose(), goal_); }
  sim::Pose pose() override { return sim_.pose(); }
  std::vector<Eigen::Vector3f> shortestPathToGoal() override { return geodesic_.path(sim_.pose().position, goal_).points; }
  double geodesicBetween(const Eigen::Vector3f& from, const Eigen::Vector3f& to) override {
    return geodesic_.distance(from, to);
  }

 private:
  const sim::Simulator& sim_;
  const EpisodeProtocol& run_;
  const nav::Geodesic& geodesic_;
  Eigen::Vector3f goal_;
  nav::ShortestPathFollower follower_;
};

/// The pose sensor of agents that use pose: the slot's simulator read live,
/// or, with pose noise, odometry advanced after every step.
struct SimulatorPose final : agents::PoseSensor {
  const sim::Simulator* sim = nullptr;
  bool noisy = false;
  sim::PoseOdometry odometry;
  sim::Pose pose() const override { return noisy ? odometry.estimate() : sim->pose(); }
};

// Salts of the per-episode noise streams: independent of the agent's seed
// and of each other.
constexpr uint64_t kActuationSalt = 0x61637475617465ull;  // "actuate"
constexpr uint64_t kPoseSalt = 0x706f7365ull;             // "pose"

/// One episode slot of a worker: a simulator for the scene it is on, the
/// agent's per-episode state and the running episode.
struct Slot {
  const EvalEpisode* item = nullptr;  ///< null: free
  std::shared_ptr<const SceneResources> resources;
  std::unique_ptr<sim::Simulator> sim;
  std::unique_ptr<agents::Agent> agent;
  std::unique_ptr<EpisodePrivileged> privileged;
  std::unique_ptr<SimulatorPose> pose;  // for agents that use pose
  EpisodeProtocol run;
  metrics::EpisodeResult record;
  Clock::time_point t0;
  std::vector<episodes::TrajectoryStep> trace;  ///< reused between episodes (--trajectories only)
};

/// One worker thread: B slots run B episodes in lockstep, and the model is
/// asked for their B actions in one call. An episode's result depends only
/// on the episode (its seed comes from its id), never on its slot or batch.
class Worker {
 public:
  Worker(const agents::AgentSpec& spec, std::shared_ptr<const agents::AgentModel> model, const EvalRequest& request,
         SceneCache& cache, TrajectoryMapCache& maps)
      : spec_(spec), model_(std::move(model)), request_(request), cache_(cache), maps_(maps),
        slots_(static_cast<size_t>(request.batch)) {
    for (Slot& s : slots_) s.agent = model_->newAgent();
  }

  /// Runs episodes handed out by `next` (null when none are left) until all
  /// are done; `done` gets every result and the episode's step count.
  template <typename Next, typename Done>
  void run(Next&& next, Done&& done) {
    std::vector<Slot*> active;
    std::vector<agents::Agent*> agents;
    std::vector<agents::StepObservation> observations;
    std::vector<sim::Action> actions;
    std::vector<std::string> errors;
    while (true) {
      for (Slot& slot : slots_) {
        // Invalid episodes finish at once: keep filling the slot.
        while (!slot.item) {
          const EvalEpisode* item = next();
          if (!item) break;
          if (std::optional<metrics::EpisodeResult> r = begin(slot, *item)) done(*r, 0);
        }
      }
      active.clear();
      for (Slot& slot : slots_)
        if (slot.item) active.push_back(&slot);
      if (active.empty()) return;
      agents.clear();
      observations.clear();
      for (Slot* slot : active) {
        agents.push_back(slot->agent.get());
        agents::StepObservation so;
        const sim::Observation& o = slot->run.observation();
        so.rgb = o.rgb;
        so.depth = o.depth;
        so.collided = o.collided;
        observations.push_back(so);
      }
      actions.assign(active.size(), sim::Action::Stop);
      errors.assign(active.size(), std::string());
      const auto t_agent = Clock::now();
      try {
        model_->actBatch(agents, observations, actions, errors);
      } catch (const std::exception& e) {
        for (std::string& err : errors) err = e.what();
      }
      agent_seconds_ += std::chrono::duration<double>(Clock::now() - t_agent).count();
      for (size_t i = 0; i < active.size(); ++i) {
        Slot& slot = *active[i];
        bool over = false;
        if (!errors[i].empty()) {
          const std::string why = fmt::format("agent threw at step {}: {}", slot.run.steps(), errors[i]);
          over = slot.run.step(actions[i], &why);
          // A failed agent may be in any state: a fresh one (the model stays).
          slot.agent = model_->newAgent();
        } else {
          over = slot.run.step(actions[i]);
          if (slot.pose && slot.pose->noisy) slot.pose->odometry.advance(slot.sim->pose());
          if (!request_.trajectories_dir.empty()) {
            const bool moved = actions[i] != sim::Action::Stop;
            slot.trace.push_back({slot.sim->pose(), true, actions[i], moved && slot.run.observation().collided});
          }
        }
        if (over) done(finish(slot), slot.run.steps());
      }
    }
  }

  /// Seconds spent inside the agent's actBatch so far.
  double agentSeconds() const { return agent_seconds_; }

  std::string rendererInfo() const {
    for (const Slot& s : slots_)
      if (s.sim && s.sim->renderer()) return s.sim->renderer()->backendInfo();
    return {};
  }

 private:
  /// Starts `item` in `slot`; a result when the episode cannot be run.
  std::optional<metrics::EpisodeResult> begin(Slot& slot, const EvalEpisode& item) {
    const episodes::Episode& ep = item.episode;
    metrics::EpisodeResult& r = slot.record;
    r = metrics::EpisodeResult();
    r.episode_id = ep.episode_id;
    r.scene_id = ep.scene_id;
    r.path_type = ep.path_type;
    r.difficulty = ep.difficulty;
    r.agent = spec_.name();
    r.length_shortest = ep.length_shortest;
    if (!metrics::isValidShortestLength(ep.length_shortest))
      return invalid(ep, fmt::format("length_shortest {} m is not finite and > 0", ep.length_shortest));
    switchScene(slot, item.scene_path);
    // The clock starts after scene loading: wall time is the episode's own.
    slot.t0 = Clock::now();
    const SceneResources& res = *slot.resources;
    if (const std::string why = startProblem(ep, *res.space, item.scene_path); !why.empty()) return invalid(ep, why);
    const sim::Observation goalObs = slot.run.start(*slot.sim, ep, request_.max_steps);
    slot.sim->seedNoise(mixSeed(episodeSeed(ep) ^ kActuationSalt));
    slot.privileged.reset();
    if (spec_.privileged()) {
      slot.privileged = std::make_unique<EpisodePrivileged>(*slot.sim, slot.run, *res.geodesic, ep, request_.sim.forward_step,
                                                            request_.sim.turn_deg);
    }
    if (!request_.trajectories_dir.empty()) slot.trace.assign(1, episodes::TrajectoryStep{slot.sim->pose()});
    slot.item = &item;
    try {
      agents::EpisodeStart es;
      es.goal.rgb = goalObs.rgb;
      es.goal.depth = goalObs.depth;
      es.protocol = sim::protocolOf(request_.sim);
      es.seed = episodeSeed(ep);
      es.privileged = slot.privileged.get();
      if (spec_.usesPose()) {
        if (!slot.pose) slot.pose = std::make_unique<SimulatorPose>();
        slot.pose->sim = slot.sim.get();
        slot.pose->noisy = request_.pose_noise.active();
        if (slot.pose->noisy) slot.pose->odometry.reset(request_.pose_noise, slot.sim->pose(), mixSeed(episodeSeed(ep) ^ kPoseSalt));
        es.pose = slot.pose.get();
      }
      slot.agent->reset(es);
    } catch (const std::exception& e) {
      slot.run.failAtStart(fmt::format("agent threw at reset: {}", e.what()));
      slot.agent = model_->newAgent();
      return finish(slot);
    }
    return std::nullopt;
  }

  /// Scores the slot's episode and frees the slot.
  metrics::EpisodeResult finish(Slot& slot) {
    const episodes::Episode& ep = slot.item->episode;
    const SceneResources& res = *slot.resources;
    const Eigen::Vector3f final_pos = slot.sim->pose().position;
    metrics::EpisodeResult r = slot.record;
    const metrics::EpisodeScore score = slot.run.score();
    metrics::applyScore(r, slot.run.end(), score);
    r.final_geodesic_to_goal = res.geodesic->distance(final_pos, ep.goal.toPose().position);
    r.min_distance_to_goal = slot.run.minDistanceToGoal();
    r.first_step_within_success = slot.run.firstStepWithinSuccess();
    r.goal_in_view_within_success = slot.run.goalInViewWithinSuccess();
    r.steps = slot.run.steps();
    r.collisions = slot.run.collisions();
    r.wall_seconds = std::chrono::duration<double>(Clock::now() - slot.t0).count();
    if (!request_.trajectories_dir.empty()) writeTrajectory(ep, res, slot.trace, r);
    slot.item = nullptr;
    slot.privileged.reset();
    return r;
  }

  metrics::EpisodeResult invalid(const episodes::Episode& ep, std::string why) const {
    return metrics::invalidEpisodeResult(spec_.name(), ep.path_type, ep.difficulty,
                                         ep.scene_id, ep.episode_id, ep.length_shortest, std::move(why));
  }

  /// The episode's picture and its steps as JSON (outside its wall time);
  /// throws navbench::Error when they cannot be written.
  void writeTrajectory(const episodes::Episode& ep, const SceneResources& res,
                       const std::vector<episodes::TrajectoryStep>& trace, const metrics::EpisodeResult& r) {
    std::vector<Eigen::Vector3f> walked;  // the feet wherever they went: STOP adds no point
    for (const episodes::TrajectoryStep& t : trace)
      if (!t.has_action || t.action != sim::Action::Stop) walked.push_back(t.pose.position);
    const std::shared_ptr<const scenes::TopDownMap> base = maps_.get(res);
    const sim::Pose start = ep.start.toPose();
    const std::vector<Eigen::Vector3f> shortest =
        res.geodesic->path(start.position, ep.goal.toPose().position).points;
    const std::string file = trajectoryPicturePath(request_.trajectories_dir, ep);
    std::error_code ec;
    std::filesystem::create_directories(std::filesystem::path(file).parent_path(), ec);
    if (ec) fail("cannot create '{}': {}", std::filesystem::path(file).parent_path().string(), ec.message());
    sim::writePng(file, drawTrajectoryPicture(*base, ep, walked, shortest, r));
    writeFileAtomic(trajectoryDataPath(request_.trajectories_dir, ep), episodes::trajectoryJson(ep, r.agent, trace));
  }

  void switchScene(Slot& slot, const std::string& path) {
    if (slot.resources && slot.resources->path == path) return;
    // Drop the old simulator (and its EGL context, unless a slot still on
    // that home shares it) before making the new one.
    slot.sim.reset();
    slot.resources = cache_.get(path);
    sim::SimulatorConfig config = request_.sim;
    config.rgb = config.rgb && (spec_.sensors().rgb || request_.render_all_sensors);
    config.depth = config.depth && (spec_.sensors().depth || request_.render_all_sensors);
    // The slots on one home draw with one renderer, one frame after another
    // as they would with B: one context and one copy of the textures, and on
    // llvmpipe about 10% less time a frame than B contexts taking turns
    // (`bench sim --per-thread B [--own-renderers]`).
    std::shared_ptr<sim::Renderer> renderer;
    for (const Slot& other : slots_)
      if (&other != &slot && other.sim && other.resources && other.resources->path == path) {
        renderer = other.sim->sharedRenderer();
        if (renderer) break;
      }
    slot.sim = std::make_unique<sim::Simulator>(slot.resources->scene, slot.resources->collision, config,
                                                std::move(renderer));
  }

  const agents::AgentSpec& spec_;
  std::shared_ptr<const agents::AgentModel> model_;
  const EvalRequest& request_;
  SceneCache& cache_;
  TrajectoryMapCache& maps_;
  double agent_seconds_ = 0.0;
  std::vector<Slot> slots_;
};

}  // namespace

uint64_t episodeSeed(const episodes::Episode& e) {
  return mixSeed(fnv1a(fmt::format("{}/{}/{}/{}", pathTypeName(e.path_type), difficultyName(e.difficulty),
                                   e.scene_id, e.episode_id)));
}

EvalStats runEvaluation(const agents::AgentSpec& agent, const EvalRequest& request) {
  if (request.threads < 1) fail("--threads must be >= 1, got {}", request.threads);
  if (request.batch < 1) fail("--batch must be >= 1, got {}", request.batch);
  if (request.compute_threads < 0) fail("compute threads must be >= 0, got {}", request.compute_threads);
  if (request.max_steps < 1) fail("max_steps must be >= 1, got {}", request.max_steps);
  EvalStats stats;

  // Run scene by scene (stable within a scene) so each worker switches scenes
  // rarely; the order does not change any result.
  std::vector<size_t> order(request.episodes.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return request.episodes[a].scene_path < request.episodes[b].scene_path;
  });

  std::shared_ptr<SceneCache> cachePtr =
      request.cache ? request.cache : std::make_shared<SceneCache>(request.up, request.sim.agent);
  SceneCache& cache = *cachePtr;
  const double loadBefore = cache.loadSeconds();
  TrajectoryMapCache maps;  // rendered only when pictures are asked for

  // No more workers than batches of episodes.
  const size_t batches = (order.size() + static_cast<size_t>(request.batch) - 1) / static_cast<size_t>(request.batch);
  const int k = std::max(1, std::min<int>(request.threads, static_cast<int>(std::max<size_t>(1, batches))));
  const ThreadBudget budget = planThreadBudget(k, request.compute_threads);
  stats.workers = budget.workers;
  stats.compute_threads_per_worker = budget.per_worker;
  if (request.preload_scenes) {
    std::vector<std::string> paths;
    for (size_t i : order)
      if (paths.empty() || paths.back() != request.episodes[i].scene_path) paths.push_back(request.episodes[i].scene_path);
    parallelFor(paths.size(), k, [&](size_t i) { cache.get(paths[i]); });
  }
  // The model is loaded once, before the clock starts, and shared.
  const std::shared_ptr<const agents::AgentModel> model = agent.model();
  // B renderers per worker draw one after another: the share is per worker.
  sim::Renderer::planThreads(budget.per_worker, request.sim.camera);
  const auto t0 = Clock::now();
  std::atomic<size_t> next{0};
  std::atomic<bool> stop{false};
  std::atomic<long long> steps{0};
  std::atomic<size_t> done{0};
  std::mutex rendererMutex;
  parallelFor(static_cast<size_t>(k), k, [&](size_t) {
    try {
      Worker worker(agent, model, request, cache, maps);
      worker.run(
        [&]() -> const EvalEpisode* {
          const size_t i = next.fetch_add(1);
          return stop || stopRequested() || i >= order.size() ? nullptr : &request.episodes[order[i]];
        },
        [&](const metrics::EpisodeResult& r, int s) {
          steps += s;
          ++done;
          if (request.on_result) request.on_result(r);
        });
      std::lock_guard<std::mutex> lock(rendererMutex);
      if (stats.renderer.empty()) stats.renderer = worker.rendererInfo();
      stats.agent_seconds += worker.agentSeconds();
    } catch (...) {
      stop = true;  // the other workers finish their running episodes and stop
      throw;
    }
  });

  stats.episodes = done;
  stats.steps = steps;
  stats.scene_load_seconds = cache.loadSeconds() - loadBefore;
  stats.wall_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return stats;
}

}  // namespace navbench::eval
