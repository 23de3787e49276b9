#include "eval/Evaluator.h"

#include "eval/SceneCache.h"
#include "eval/TrajectoryPicture.h"
#include "nav/ShortestPathFollower.h"
#include "metrics/Spl.h"
#include "core/Error.h"
#include "core/Hash.h"
#include "core/ParallelFor.h"
#include "core/SeededRng.h"
#include "sim/ImageIO.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <filesystem>
#include <mutex>
#include <numeric>
#include <thread>

namespace navbench::eval {

namespace {

using Clock = std::chrono::steady_clock;

metrics::Point3 point(const Eigen::Vector3f& p) { return {p.x(), p.y(), p.z()}; }
metrics::Point3 point(const std::array<double, 3>& p) { return {p[0], p[1], p[2]}; }

/// Ground truth for privileged agents, answered on the episode's geodesic and
/// the simulator's true pose.
class EpisodePrivileged final : public agents::PrivilegedInfo {
 public:
  EpisodePrivileged(const sim::Simulator& sim, const nav::Geodesic& geodesic,
                    const episodes::Episode& episode, float forward_step, float turn_deg)
      : sim_(sim),
        geodesic_(geodesic),
        goal_(episode.goal.toPose().position),
        goalStored_(point(episode.goal.position)),
        follower_(geodesic, forward_step, turn_deg) {}

  double geodesicToGoal() override { return geodesic_.distance(sim_.pose().position, goal_); }
  double euclideanToGoal() override {
    // Exactly what the success criterion computes: the same function, the
    // goal in the file's double precision.
    return metrics::euclideanDistance(point(sim_.pose().position), goalStored_);
  }
  sim::Action shortestPathAction() override { return follower_.nextAction(sim_.pose(), goal_); }
  sim::Pose pose() override { return sim_.pose(); }

 private:
  const sim::Simulator& sim_;
  const nav::Geodesic& geodesic_;
  Eigen::Vector3f goal_;
  metrics::Point3 goalStored_;
  nav::ShortestPathFollower follower_;
};

/// One worker thread's state: its agent, and a simulator for the scene it is on.
class Worker {
 public:
  Worker(const agents::AgentSpec& spec, const EvalRequest& request, SceneCache& cache,
         TrajectoryMapCache& maps)
      : spec_(spec), request_(request), cache_(cache), maps_(maps), agent_(spec.create()) {}

  metrics::EpisodeResult run(const EvalEpisode& item, long long& steps_out) {
    const episodes::Episode& ep = item.episode;
    metrics::EpisodeResult r;
    r.episode_id = ep.episode_id;
    r.scene_id = ep.scene_id;
    r.path_type = ep.path_type;
    r.difficulty = ep.difficulty;
    r.agent = spec_.name();
    r.length_shortest = ep.length_shortest;

    if (!metrics::isValidShortestLength(ep.length_shortest)) {
      return invalid(ep, fmt::format("length_shortest {} m is not finite and > 0", ep.length_shortest));
    }
    switchScene(item.scene_path);
    // The clock starts after scene loading: wall time is the episode's own.
    const auto t0 = Clock::now();
    const SceneResources& res = *resources_;
    const sim::Pose start = ep.start.toPose();
    const sim::Pose goalPose = ep.goal.toPose();
    if (!start.isFinite() || !goalPose.isFinite()) return invalid(ep, "start or goal pose is not finite");
    if (!res.space->snap(start.position, 0.1f)) {
      return invalid(ep, fmt::format("start_position [{:.3f}, {:.3f}, {:.3f}] is not navigable in '{}'",
                                     start.position.x(), start.position.y(), start.position.z(),
                                     item.scene_path));
    }

    const sim::Observation goalObs = sim_->renderAt(goalPose);
    const sim::Observation* obs = &sim_->reset(start);
    std::unique_ptr<EpisodePrivileged> privileged;
    if (spec_.privileged()) {
      privileged = std::make_unique<EpisodePrivileged>(*sim_, *res.geodesic, ep, request_.sim.forward_step,
                                                       request_.sim.turn_deg);
    }

    metrics::EpisodeEnd end;
    end.goal_position = point(ep.goal.position);
    end.length_shortest = ep.length_shortest;
    int steps = 0;
    int collisions = 0;
    double path = 0.0;
    // Positions are only kept when pictures were asked for.
    std::vector<Eigen::Vector3f>* walked = request_.trajectories_dir.empty() ? nullptr : &walked_;
    if (walked) walked->assign(1, sim_->pose().position);
    try {
      agents::EpisodeStart es;
      es.goal.rgb = goalObs.rgb;
      es.goal.depth = goalObs.depth;
      es.seed = episodeSeed(ep);
      es.privileged = privileged.get();
      agent_->reset(es);
      while (steps < request_.max_steps) {
        agents::StepObservation so;
        so.rgb = obs->rgb;
        so.depth = obs->depth;
        so.collided = obs->collided;
        const sim::Action action = agent_->act(so);
        ++steps;
        if (action == sim::Action::Stop) {
          end.stop_called = true;
          break;
        }
        obs = &sim_->step(action);
        path += obs->moved;
        collisions += obs->collided ? 1 : 0;
        if (walked) walked->push_back(sim_->pose().position);
      }
    } catch (const std::exception& e) {
      end.agent_error = true;
      end.agent_error_message = fmt::format("agent threw at step {}: {}", steps, e.what());
      // A throwing agent may have left itself in any state: start afresh.
      agent_ = spec_.create();
    }
    const Eigen::Vector3f final_pos = sim_->pose().position;
    end.final_position = point(final_pos);
    end.path_length = path;
    const metrics::EpisodeScore score = metrics::scoreEpisode(end);
    metrics::applyScore(r, end, score);
    r.final_geodesic_to_goal = res.geodesic->distance(final_pos, goalPose.position);
    r.steps = steps;
    r.collisions = collisions;
    r.wall_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    steps_out += steps;
    if (walked) writeTrajectory(ep, res, *walked, r);
    return r;
  }

  std::string rendererInfo() {
    return sim_ && sim_->renderer() ? sim_->renderer()->backendInfo() : std::string();
  }

 private:
  metrics::EpisodeResult invalid(const episodes::Episode& ep, std::string why) const {
    return metrics::invalidEpisodeResult(spec_.name(), ep.path_type, ep.difficulty,
                                         ep.scene_id, ep.episode_id, ep.length_shortest, std::move(why));
  }

  /// The episode's picture (outside its wall time); throws navbench::Error
  /// when it cannot be written.
  void writeTrajectory(const episodes::Episode& ep, const SceneResources& res,
                       const std::vector<Eigen::Vector3f>& walked, const metrics::EpisodeResult& r) {
    const std::shared_ptr<const scenes::TopDownMap> base = maps_.get(res);
    const sim::Pose start = ep.start.toPose();
    const std::vector<Eigen::Vector3f> shortest =
        res.geodesic->path(start.position, ep.goal.toPose().position).points;
    const std::string file = trajectoryPicturePath(request_.trajectories_dir, ep);
    std::error_code ec;
    std::filesystem::create_directories(std::filesystem::path(file).parent_path(), ec);
    if (ec) fail("cannot create '{}': {}", std::filesystem::path(file).parent_path().string(), ec.message());
    sim::writePng(file, drawTrajectoryPicture(*base, ep, walked, shortest, r));
  }

  void switchScene(const std::string& path) {
    if (resources_ && resources_->path == path) return;
    // Drop the old simulator (and its EGL context) before making the new one.
    sim_.reset();
    resources_ = cache_.get(path);
    sim::SimulatorConfig config = request_.sim;
    config.rgb = config.rgb && (spec_.sensors().rgb || request_.render_all_sensors);
    config.depth = config.depth && (spec_.sensors().depth || request_.render_all_sensors);
    sim_ = std::make_unique<sim::Simulator>(resources_->scene, resources_->collision, config);
  }

  const agents::AgentSpec& spec_;
  const EvalRequest& request_;
  SceneCache& cache_;
  TrajectoryMapCache& maps_;
  std::vector<Eigen::Vector3f> walked_;  ///< reused between episodes
  std::unique_ptr<agents::Agent> agent_;
  std::shared_ptr<const SceneResources> resources_;
  std::unique_ptr<sim::Simulator> sim_;
};

}  // namespace

uint64_t episodeSeed(const episodes::Episode& e) {
  return mixSeed(fnv1a(fmt::format("{}/{}/{}/{}", pathTypeName(e.path_type), difficultyName(e.difficulty),
                                   e.scene_id, e.episode_id)));
}

EvalStats runEvaluation(const agents::AgentSpec& agent, const EvalRequest& request) {
  if (request.threads < 1) fail("--threads must be >= 1, got {}", request.threads);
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
  std::atomic<size_t> next{0};
  std::atomic<bool> stop{false};
  std::atomic<long long> steps{0};
  std::atomic<size_t> done{0};
  std::mutex errorMutex;
  std::exception_ptr firstError;
  std::string renderer;
  TrajectoryMapCache maps;  // rendered only when pictures are asked for

  const int k = std::max(1, std::min<int>(request.threads, std::max<size_t>(1, order.size())));
  if (request.preload_scenes) {
    std::vector<std::string> paths;
    for (size_t i : order) {
      if (paths.empty() || paths.back() != request.episodes[i].scene_path) {
        paths.push_back(request.episodes[i].scene_path);
      }
    }
    std::atomic<size_t> nextScene{0};
    auto load = [&] {
      try {
        for (size_t i = nextScene++; i < paths.size(); i = nextScene++) cache.get(paths[i]);
      } catch (...) {
        // The cache keeps the error; the loop below rethrows it on this thread.
      }
    };
    std::vector<std::thread> loaders;
    for (int i = 1; i < k; ++i) loaders.emplace_back(load);
    load();
    for (auto& t : loaders) t.join();
    for (const std::string& p : paths) cache.get(p);
  }
  sim::Renderer::planThreads(k, request.sim.camera);
  const auto t0 = Clock::now();
  auto work = [&](int index) {
    try {
      Worker worker(agent, request, cache, maps);
      while (!stop) {
        const size_t i = next.fetch_add(1);
        if (i >= order.size()) break;
        long long s = 0;
        const metrics::EpisodeResult r = worker.run(request.episodes[order[i]], s);
        steps += s;
        ++done;
        if (request.on_result) request.on_result(r);
        if (index == 0 && renderer.empty()) renderer = worker.rendererInfo();
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(errorMutex);
      if (!firstError) firstError = std::current_exception();
      stop = true;
    }
  };
  std::vector<std::thread> threads;
  for (int i = 1; i < k; ++i) threads.emplace_back(work, i);
  work(0);
  for (auto& t : threads) t.join();
  if (firstError) std::rethrow_exception(firstError);

  stats.episodes = done;
  stats.steps = steps;
  stats.renderer = renderer;
  stats.scene_load_seconds = cache.loadSeconds() - loadBefore;
  stats.wall_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return stats;
}

}  // namespace navbench::eval
