#include "eval/VectorEnv.h"

#include "core/Error.h"
#include "core/SeededRng.h"
#include "eval/EpisodeProtocol.h"

#include <cmath>
#include <condition_variable>
#include <exception>
#include <functional>
#include <map>
#include <mutex>
#include <random>
#include <thread>

namespace navbench::eval {

namespace {
constexpr uint64_t kEnvSalt = 0x76656e76ull;    // "venv"
constexpr uint64_t kNoiseSalt = 0x6e6f697365ull;  // "noise"
constexpr int kMaxStartTries = 64;  // episodes that cannot start before an env gives up
}  // namespace

struct VectorEnv::Slot {
  int index = 0;
  std::mt19937_64 rng;
  std::shared_ptr<const SceneResources> res;
  std::unique_ptr<sim::Simulator> sim;
  EpisodeProtocol run;
  sim::Observation goal;
  size_t episode = 0;
  size_t scene = 0;
  int left_in_scene = 0;
  uint64_t started = 0;
  double previous_geodesic = 0.0;
  Eigen::Vector3f previous_position = Eigen::Vector3f::Zero();  // where previous_geodesic was measured
  double episode_return = 0.0;
  EnvStepInfo info;
  size_t skipped = 0;
};

// K persistent workers: each runs the job on its own envs, so a simulator is
// only ever touched by the thread that made its EGL context.
class VectorEnv::Pool {
 public:
  explicit Pool(int threads) {
    for (int w = 1; w < threads; ++w) workers_.emplace_back([this, w] { loop(w); });
    threads_ = threads;
  }
  ~Pool() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      quit_ = true;
      ++generation_;
    }
    wake_.notify_all();
    for (std::thread& t : workers_) t.join();
  }
  int threads() const { return threads_; }
  /// Runs job(w) for every worker w (w = 0 on the calling thread); rethrows
  /// the first exception once all are done.
  void run(const std::function<void(int)>& job) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      job_ = &job;
      pending_ = threads_ - 1;
      error_ = nullptr;
      ++generation_;
    }
    wake_.notify_all();
    runOne(0);
    std::unique_lock<std::mutex> lock(mutex_);
    done_.wait(lock, [this] { return pending_ == 0; });
    job_ = nullptr;
    if (error_) std::rethrow_exception(error_);
  }

 private:
  void runOne(int w) {
    try {
      (*job_)(w);
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!error_) error_ = std::current_exception();
    }
  }
  void loop(int w) {
    uint64_t seen = 0;
    for (;;) {
      {
        std::unique_lock<std::mutex> lock(mutex_);
        wake_.wait(lock, [&] { return generation_ != seen; });
        seen = generation_;
        if (quit_) return;
      }
      runOne(w);
      {
        std::lock_guard<std::mutex> lock(mutex_);
        --pending_;
      }
      done_.notify_one();
    }
  }

  std::vector<std::thread> workers_;
  int threads_ = 1;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  const std::function<void(int)>* job_ = nullptr;
  int pending_ = 0;
  uint64_t generation_ = 0;
  bool quit_ = false;
  std::exception_ptr error_;
};

VectorEnv::VectorEnv(std::vector<EvalEpisode> episodes, VectorEnvConfig config, std::shared_ptr<SceneCache> cache)
    : config_(std::move(config)), episodes_(std::move(episodes)), cache_(std::move(cache)) {
  if (config_.num_envs < 1) fail("vector env: num_envs {} must be >= 1", config_.num_envs);
  if (config_.threads < 1 || config_.threads > config_.num_envs)
    fail("vector env: threads {} must be in 1..num_envs ({})", config_.threads, config_.num_envs);
  if (config_.max_steps < 1) fail("vector env: max_steps {} must be >= 1", config_.max_steps);
  if (config_.episodes_per_scene < 1)
    fail("vector env: episodes_per_scene {} must be >= 1", config_.episodes_per_scene);
  if (!std::isfinite(config_.reward.slack) || !std::isfinite(config_.reward.success))
    fail("vector env: reward slack {} and success {} must be finite", config_.reward.slack, config_.reward.success);
  if (episodes_.empty()) fail("vector env: no episodes");
  if (!cache_) cache_ = std::make_shared<SceneCache>(config_.up, config_.sim.agent);
  std::map<std::string, size_t> scene_index;
  for (size_t i = 0; i < episodes_.size(); ++i) {
    auto [it, fresh] = scene_index.emplace(episodes_[i].scene_path, by_scene_.size());
    if (fresh) by_scene_.emplace_back();
    by_scene_[it->second].push_back(i);
    scene_of_.push_back(it->second);
  }
  for (int i = 0; i < config_.num_envs; ++i) {
    auto s = std::make_unique<Slot>();
    s->index = i;
    s->rng.seed(mixSeed(mixSeed(config_.seed ^ kEnvSalt) + static_cast<uint64_t>(i)));
    slots_.push_back(std::move(s));
  }
  pool_ = std::make_unique<Pool>(config_.threads);
}

VectorEnv::~VectorEnv() {
  // Simulators die on the threads that made them.
  try {
    forEachSlot([](Slot& s) { s.sim.reset(); });
  } catch (...) {
  }
}

void VectorEnv::startNext(Slot& s) {
  for (int tries = 0; tries < kMaxStartTries; ++tries) {
    if (s.left_in_scene <= 0 || !s.res) {
      s.scene = static_cast<size_t>(uniformIndex(s.rng, by_scene_.size()));
      s.left_in_scene = config_.episodes_per_scene;
    }
    const std::vector<size_t>& pool = by_scene_[s.scene];
    const size_t e = pool[static_cast<size_t>(uniformIndex(s.rng, pool.size()))];
    --s.left_in_scene;
    const EvalEpisode& item = episodes_[e];
    if (!s.res || s.res->path != item.scene_path) {
      s.sim.reset();  // its EGL context first
      s.res = cache_->get(item.scene_path);
      s.sim = std::make_unique<sim::Simulator>(s.res->scene, s.res->collision, config_.sim);
    }
    if (!startProblem(item.episode, *s.res->space, item.scene_path).empty()) {
      ++s.skipped;
      s.left_in_scene = 0;  // a home whose episodes cannot start: draw another
      continue;
    }
    s.sim->seedNoise(mixSeed(config_.seed ^ kNoiseSalt ^ (static_cast<uint64_t>(s.index) << 40) ^ s.started));
    s.goal = s.run.start(*s.sim, item.episode, config_.max_steps);
    s.episode = e;
    ++s.started;
    s.episode_return = 0.0;
    s.previous_position = s.sim->pose().position;
    s.previous_geodesic = s.res->geodesic->distance(s.previous_position, item.episode.goal.toPose().position);
    return;
  }
  fail("vector env {}: {} episodes in a row could not start (starts off the navigable floor?)", s.index,
       kMaxStartTries);
}

void VectorEnv::stepSlot(Slot& s, sim::Action action) {
  const episodes::Episode& ep = episodes_[s.episode].episode;
  const bool ended = s.run.step(action);
  // A turn or a blocked move leaves the feet where they were: the geodesic
  // is a function of the position, so it is not asked again.
  const Eigen::Vector3f& at = s.sim->pose().position;
  const double d = at == s.previous_position ? s.previous_geodesic
                                             : s.res->geodesic->distance(at, ep.goal.toPose().position);
  const double progress = (std::isfinite(d) && std::isfinite(s.previous_geodesic)) ? d - s.previous_geodesic : 0.0;
  if (std::isfinite(d)) {
    s.previous_geodesic = d;
    s.previous_position = at;
  }
  EnvStepInfo info;
  info.reward = -progress - config_.reward.slack;
  if (ended) {
    const metrics::EpisodeScore score = s.run.score();
    if (score.success) info.reward += config_.reward.success;
    info.terminated = s.run.stopped();
    info.truncated = !info.terminated;
    info.success = score.success;
    info.spl = score.spl;
    info.distance_to_goal = score.final_distance_to_goal;
    info.steps = s.run.steps();
    info.episode_index = s.episode;
  }
  s.episode_return += info.reward;
  info.episode_return = s.episode_return;
  s.info = info;
  if (ended) startNext(s);
}

void VectorEnv::forEachSlot(const std::function<void(Slot&)>& fn) {
  const size_t k = static_cast<size_t>(pool_->threads());
  pool_->run([&](int w) {
    for (size_t i = static_cast<size_t>(w); i < slots_.size(); i += k) fn(*slots_[i]);
  });
}

void VectorEnv::reset() {
  forEachSlot([this](Slot& s) {
    s.left_in_scene = 0;
    s.info = EnvStepInfo();
    startNext(s);
  });
  started_ = true;
}

void VectorEnv::step(const std::vector<sim::Action>& actions) {
  if (actions.size() != slots_.size())
    fail("vector env: step() got {} actions for {} envs", actions.size(), slots_.size());
  if (!started_) reset();
  forEachSlot([&](Slot& s) { stepSlot(s, actions[static_cast<size_t>(s.index)]); });
}

const sim::Observation& VectorEnv::observation(int i) const { return slots_.at(static_cast<size_t>(i))->run.observation(); }
const sim::Observation& VectorEnv::goal(int i) const { return slots_.at(static_cast<size_t>(i))->goal; }
const EnvStepInfo& VectorEnv::info(int i) const { return slots_.at(static_cast<size_t>(i))->info; }
const episodes::Episode& VectorEnv::episode(int i) const {
  return episodes_[slots_.at(static_cast<size_t>(i))->episode].episode;
}
size_t VectorEnv::episodeIndex(int i) const { return slots_.at(static_cast<size_t>(i))->episode; }
int VectorEnv::episodeSteps(int i) const { return slots_.at(static_cast<size_t>(i))->run.steps(); }
uint64_t VectorEnv::episodesStarted(int i) const { return slots_.at(static_cast<size_t>(i))->started; }
double VectorEnv::geodesicToGoal(int i) const {
  const Slot& s = *slots_.at(static_cast<size_t>(i));
  return s.res->geodesic->distance(s.sim->pose().position, episodes_[s.episode].episode.goal.toPose().position);
}
size_t VectorEnv::skippedEpisodes() const {
  size_t n = 0;
  for (const auto& s : slots_) n += s->skipped;
  return n;
}

}  // namespace navbench::eval
