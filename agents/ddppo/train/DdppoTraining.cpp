// `navbench train ddppo` (DdppoTrain.h): rollouts, PPO updates, segments,
// checkpoints, the learning curve and the manifest.
#include "agents/ddppo/DdppoNet.h"
#include "agents/ddppo/train/DdppoTrain.h"
#include "agents/ddppo/train/LearningCurve.h"
#include "agents/ddppo/train/Ppo.h"
#include "core/AtomicFile.h"
#include "core/Error.h"
#include "core/FileHash.h"
#include "core/ParallelFor.h"
#include "core/PortablePath.h"
#include "core/Progress.h"
#include "core/SeededRng.h"
#include "demos/TrainHomes.h"
#include "episodes/Dataset.h"
#include "eval/Evaluator.h"
#include "eval/VectorEnv.h"
#include "learn/TorchIo.h"
#include "learn/TorchThreads.h"

#include <fmt/format.h>
#include <torch/torch.h>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace navbench::ddppo {

namespace fs = std::filesystem;

namespace {

constexpr uint64_t kSegmentSalt = 0x7365676dull;  // "segm"
constexpr size_t kWindow = 100;                   // training episodes the progress line averages

/// A dataset's episodes with their homes; a home of the built-in test set is refused.
std::vector<eval::EvalEpisode> loadEpisodes(const std::string& dir, const std::string& scenes) {
  std::vector<episodes::Episode> eps = episodes::readDataset(dir);
  if (eps.empty()) fail("'{}' holds no episodes", dir);
  std::vector<eval::EvalEpisode> out;
  std::map<std::string, bool> checked;
  for (episodes::Episode& e : eps) {
    std::string path = episodes::resolveScenePath(e, scenes, dir);
    if (checked.emplace(path, true).second)
      demos::refuseTestHome(path, fileFnv1aHex(path), "RL training and validation");
    out.push_back({std::move(e), std::move(path)});
  }
  return out;
}

/// The first `limit` episodes of every split (all when limit is 0).
std::vector<eval::EvalEpisode> perSplit(std::vector<eval::EvalEpisode> all, int limit) {
  if (limit <= 0) return all;
  std::map<std::string, int> taken;
  std::vector<eval::EvalEpisode> out;
  for (eval::EvalEpisode& e : all)
    if (taken[e.episode.split().name()]++ < limit) out.push_back(std::move(e));
  return out;
}

nlohmann::json methodDeviations() {
  return nlohmann::json::array(
      {"one small CNN (a patchifying layer to 16x16, two stride-2 convolutions) shared by frame and goal, in place of "
       "Habitat's ResNet-50 (GroupNorm) per image",
       "a GRU in place of a 2-layer LSTM 512",
       "the policy sees a square centre crop of the protocol camera (HFOV 120 over 640x480), rendered at the "
       "preset's size in training; Habitat renders 256x256 at HFOV 90",
       "one worker with B simulators in lockstep, not 64 GPUs of 4 (the gradient is the same as DD-PPO's "
       "all-reduce would give over the same samples)",
       "advantages normalised over each rollout; a truncated episode is treated as ended (no bootstrap), as "
       "Habitat does",
       "every checkpoint segment starts every env on a fresh episode (what makes --resume bit-identical)",
       "training episodes: the NRNS generator's test-protocol episodes made in navbench's train homes (all six "
       "splits), drawn at random; Habitat's RL set is 5000 episodes per Gibson train scene"});
}

/// One rollout's tensors (T steps of B envs; frame t is what action t saw).
struct Rollout {
  Rollout(int t, int b, int s, int hidden)
      : frames(torch::zeros({t + 1, b, 4, s, s}, torch::kUInt8)),
        goal_index(torch::zeros({t + 1, b}, torch::kInt64)),
        previous(torch::full({t + 1, b}, kStartToken, torch::kInt64)),
        masks(torch::zeros({t + 1, b})),
        actions(torch::zeros({t, b}, torch::kInt64)),
        log_probs(torch::zeros({t, b})),
        rewards(torch::zeros({t, b})),
        not_done(torch::zeros({t, b})),
        values(torch::zeros({t + 1, b})),
        h0(torch::zeros({b, hidden})) {}
  uint8_t* frame(int64_t t, int64_t b) {
    return frames.data_ptr<uint8_t>() + (t * frames.size(1) + b) * frames.stride(1);
  }
  torch::Tensor frames, goal_index, previous, masks, actions, log_probs, rewards, not_done, values, h0;
  std::vector<torch::Tensor> goals;  // packed goal frames, 4 x S x S each
};

struct EpisodeStat {
  double ret = 0.0;
  bool success = false;
  double spl = 0.0;
};

std::string checkpointName(long long steps) { return fmt::format("step_{:010d}", steps); }

/// The newest complete checkpoint under DIR/checkpoints ("" if none).
std::string newestCheckpoint(const fs::path& dir) {
  std::string best;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir / "checkpoints", ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("step_", 0) != 0 || name.find('.') != std::string::npos) continue;  // *.tmp
    if (!fs::exists(e.path() / "state.json") || !fs::exists(e.path() / "checkpoint.pt")) continue;
    if (name > best) best = name;
  }
  return best.empty() ? best : (dir / "checkpoints" / best).string();
}

class DdppoRun {
 public:
  explicit DdppoRun(const DdppoTrainRequest& r)
      : r_(r), p_(r.preset), out_(r.out), net_(nullptr), optimizer_(nullptr) {
    validate();
    train_ = loadEpisodes(r.episodes_dir, r.scenes);
    if (r.write && !r.val_episodes.empty())
      val_ = perSplit(loadEpisodes(r.val_episodes, r.scenes), r.val_limit);
    torch_threads_ = r.torch_threads > 0 ? r.torch_threads : hardwareThreads();
    learn::configureTorchThreads(torch_threads_);
    torch::manual_seed(r.seed);
    net_ = DdppoNet(p_.shape);
    optimizer_ = std::make_unique<torch::optim::Adam>(net_->parameters(),
                                                      torch::optim::AdamOptions(p_.lr).eps(1e-5));
    steps_per_update_ = static_cast<long long>(p_.num_envs) * p_.rollout;
    updates_per_segment_ = std::max<long long>(1, p_.checkpoint_every / steps_per_update_);
    cache_ = std::make_shared<eval::SceneCache>(scenes::UpAxis::Y, sim::AgentShape{});
  }

  DdppoTrainResult run() {
    const auto t0 = learn::Clock::now();
    restore();
    if (r_.write && steps_ > 0) maybeEvaluate();  // a run stopped between its checkpoint and the curve point
    const long long start_steps = steps_;
    while (steps_ < p_.steps) {
      startSegment();
      for (long long u = 0; u < updates_per_segment_ && steps_ < p_.steps; ++u) {
        collect();
        update();
        ++updates_;
        steps_ += steps_per_update_;
        progress(start_steps, t0, false);
      }
      if (r_.write) {
        checkpoint();
        if (r_.after_checkpoint) r_.after_checkpoint(steps_);
        maybeEvaluate();
      }
    }
    timing_.total = learn::secondsSince(t0);
    timing_.scene_load = cache_->loadSeconds();
    progress(start_steps, t0, true);
    DdppoTrainResult res;
    res.steps = steps_;
    res.steps_this_session = steps_ - start_steps;
    res.timing = timing_;
    res.episodes = episodes_;
    std::tie(res.mean_return, res.success) = windowMeans();
    if (r_.write) res.model_json = (out_ / "model.json").string();
    return res;
  }

 private:
  void validate() const {
    if (r_.out.empty()) fail("train ddppo: no output directory");
    if (p_.num_envs < 1) fail("train ddppo: num_envs {} must be >= 1", p_.num_envs);
    if (p_.rollout < 1) fail("train ddppo: rollout {} must be >= 1", p_.rollout);
    if (p_.minibatches < 1 || p_.num_envs % p_.minibatches != 0)
      fail("train ddppo: minibatches {} must divide num_envs {}", p_.minibatches, p_.num_envs);
    if (p_.ppo_epochs < 1) fail("train ddppo: ppo_epochs {} must be >= 1", p_.ppo_epochs);
    if (p_.steps < 1) fail("train ddppo: --steps {} must be >= 1", p_.steps);
    if (p_.eval_every < 1 || p_.checkpoint_every < 1)
      fail("train ddppo: eval_every {} and checkpoint_every {} must be >= 1", p_.eval_every, p_.checkpoint_every);
    if (r_.threads < 1 || r_.threads > p_.num_envs)
      fail("train ddppo: --threads {} must be in 1..num_envs ({})", r_.threads, p_.num_envs);
    if (!(p_.lr > 0.0) || !(p_.clip > 0.0) || !(p_.gamma > 0.0 && p_.gamma <= 1.0) ||
        !(p_.lambda >= 0.0 && p_.lambda <= 1.0))
      fail("train ddppo: lr {} and clip {} must be > 0, gamma {} in (0, 1], lambda {} in [0, 1]", p_.lr, p_.clip,
           p_.gamma, p_.lambda);
  }

  nlohmann::json settings() const {
    nlohmann::json s = ddppoPresetJson(p_);
    s.erase("steps");  // a resumed run may go further
    s.erase("eval_every");
    s["seed"] = r_.seed;
    s["episodes"] = pathName(r_.episodes_dir);
    s["training_episodes"] = train_.size();
    return s;
  }

  void restore() {
    std::error_code ec;
    const std::string last = newestCheckpoint(out_);
    if (!r_.write) return;
    if (!r_.resume) {
      if (!last.empty() || fs::exists(out_ / "model.json", ec))
        fail("'{}' already holds a trained or training model: pass --resume to continue it, or pick another "
             "directory",
             out_.string());
      fs::create_directories(out_, ec);
      if (ec) fail("cannot create '{}': {}", out_.string(), ec.message());
      writeCurve(out_ / "curve.csv", {});
      return;
    }
    if (last.empty()) {
      fs::create_directories(out_, ec);
      writeCurve(out_ / "curve.csv", {});
      return;
    }
    const fs::path state_path = fs::path(last) / "state.json";
    const nlohmann::json state = learn::readJson(state_path);
    const nlohmann::json wanted = settings();
    try {
      for (const auto& [key, value] : wanted.items()) {
        if (!state.at("settings").contains(key) || state["settings"][key] != value)
          fail("cannot resume '{}': its '{}' is {}, this run asks for {}", out_.string(), key,
               state["settings"].value(key, nlohmann::json()).dump(), value.dump());
      }
      steps_ = state.at("steps").get<long long>();
      updates_ = state.at("updates").get<long long>();
      episodes_ = state.at("episodes").get<long long>();
      wall_before_ = state.at("wall_seconds").get<double>();
      for (const auto& e : state.at("window")) window_.push_back({e.at(0).get<double>(), e.at(1).get<bool>(), e.at(2).get<double>()});
    } catch (const nlohmann::json::exception& e) {
      fail("'{}': malformed checkpoint state: {}", state_path.string(), e.what());
    }
    learn::loadTrainingArchive(fs::path(last) / "checkpoint.pt", *net_, *optimizer_);
    // Curve rows past the checkpoint belong to a run that did not get to save.
    std::vector<CurveRow> rows = readCurve(out_ / "curve.csv");
    rows.erase(std::remove_if(rows.begin(), rows.end(), [&](const CurveRow& c) { return c.steps > steps_; }), rows.end());
    writeCurve(out_ / "curve.csv", rows);
    std::fprintf(stderr, "ddppo: resumed from %s (%lld of %lld steps done)\n", pathName(last).c_str(), steps_, p_.steps);
  }

  void startSegment() {
    const long long segment = updates_ / updates_per_segment_;
    eval::VectorEnvConfig c;
    c.num_envs = p_.num_envs;
    c.threads = r_.threads;
    c.max_steps = p_.max_steps;
    c.sim.camera.width = c.sim.camera.height = p_.shape.size;
    c.sim.camera.hfov_deg = static_cast<float>(p_.shape.hfov_deg);
    c.reward.slack = p_.slack;
    c.reward.success = p_.success_reward;
    c.seed = mixSeed(r_.seed ^ kSegmentSalt) + static_cast<uint64_t>(segment);
    c.episodes_per_scene = p_.episodes_per_scene;
    env_.reset();
    const auto t0 = learn::Clock::now();
    env_ = std::make_unique<eval::VectorEnv>(train_, c, cache_);
    env_->reset();
    ro_ = std::make_unique<Rollout>(p_.rollout, p_.num_envs, p_.shape.size, p_.shape.hidden);
    h_ = torch::zeros({p_.num_envs, p_.shape.hidden});
    current_goals_.assign(static_cast<size_t>(p_.num_envs), torch::Tensor());
    for (int b = 0; b < p_.num_envs; ++b) {
      packFrame(env_->observation(b).rgb, env_->observation(b).depth, p_.shape.size, ro_->frame(0, b));
      current_goals_[static_cast<size_t>(b)] = packGoal(b);
    }
    timing_.simulation += learn::secondsSince(t0);
  }

  torch::Tensor packGoal(int b) const {
    torch::Tensor g = torch::empty({4, p_.shape.size, p_.shape.size}, torch::kUInt8);
    packFrame(env_->goal(b).rgb, env_->goal(b).depth, p_.shape.size, g.data_ptr<uint8_t>());
    return g;
  }

  void collect() {
    Rollout& ro = *ro_;
    const int T = p_.rollout, B = p_.num_envs;
    // The carried-over first row: the goals running now, numbered 0..B-1.
    ro.goals = current_goals_;
    ro.goal_index[0].copy_(torch::arange(B, torch::kInt64));
    ro.h0.copy_(h_);
    torch::Tensor goal_emb;
    {
      torch::NoGradGuard no_grad;
      const auto t0 = learn::Clock::now();
      goal_emb = net_->encode(torch::stack(current_goals_));
      timing_.inference += learn::secondsSince(t0);
    }
    auto prev = ro.previous.accessor<int64_t, 2>();
    auto masks = ro.masks.accessor<float, 2>();
    auto gidx = ro.goal_index.accessor<int64_t, 2>();
    auto rewards = ro.rewards.accessor<float, 2>();
    auto not_done = ro.not_done.accessor<float, 2>();
    std::vector<sim::Action> actions(static_cast<size_t>(B));
    for (int t = 0; t <= T; ++t) {
      torch::Tensor a;
      {
        torch::NoGradGuard no_grad;
        const auto t0 = learn::Clock::now();
        torch::Tensor h = h_ * ro.masks[t].unsqueeze(1);
        auto [logits, value] = net_->step(net_->encode(ro.frames[t]), goal_emb, ro.previous[t], h);
        ro.values[t].copy_(value);
        timing_.inference += learn::secondsSince(t0);
        if (t == T) break;  // the bootstrap value only: the next rollout takes this step
        h_ = h;
        a = torch::multinomial(torch::softmax(logits, 1), 1).squeeze(1);
        ro.actions[t].copy_(a);
        ro.log_probs[t].copy_(torch::log_softmax(logits, 1).gather(1, a.unsqueeze(1)).squeeze(1));
      }
      const auto t0 = learn::Clock::now();
      auto act = a.accessor<int64_t, 1>();
      for (int b = 0; b < B; ++b) actions[static_cast<size_t>(b)] = toAction(act[b]);
      env_->step(actions);
      std::vector<int> fresh;
      for (int b = 0; b < B; ++b) {
        const eval::EnvStepInfo& info = env_->info(b);
        rewards[t][b] = static_cast<float>(info.reward);
        not_done[t][b] = info.done() ? 0.0f : 1.0f;
        packFrame(env_->observation(b).rgb, env_->observation(b).depth, p_.shape.size, ro.frame(t + 1, b));
        if (info.done()) {
          masks[t + 1][b] = 0.0f;
          prev[t + 1][b] = kStartToken;
          current_goals_[static_cast<size_t>(b)] = packGoal(b);
          ro.goals.push_back(current_goals_[static_cast<size_t>(b)]);
          gidx[t + 1][b] = static_cast<int64_t>(ro.goals.size()) - 1;
          fresh.push_back(b);
          window_.push_back({info.episode_return, info.success, info.spl});
          if (window_.size() > kWindow) window_.pop_front();
          ++episodes_;
        } else {
          masks[t + 1][b] = 1.0f;
          prev[t + 1][b] = 1 + act[b];
          gidx[t + 1][b] = gidx[t][b];
        }
      }
      timing_.simulation += learn::secondsSince(t0);
      if (!fresh.empty()) {
        torch::NoGradGuard no_grad;
        const auto t1 = learn::Clock::now();
        std::vector<torch::Tensor> g;
        for (int b : fresh) g.push_back(current_goals_[static_cast<size_t>(b)]);
        const torch::Tensor e = net_->encode(torch::stack(g));
        for (size_t k = 0; k < fresh.size(); ++k) goal_emb[fresh[k]].copy_(e[static_cast<int64_t>(k)]);
        timing_.inference += learn::secondsSince(t1);
      }
    }
  }

  void update() {
    Rollout& ro = *ro_;
    const auto t0 = learn::Clock::now();
    const int T = p_.rollout, B = p_.num_envs;
    torch::Tensor adv, returns;
    {
      torch::NoGradGuard no_grad;
      adv = generalizedAdvantages(ro.rewards, ro.values, ro.not_done, p_.gamma, p_.lambda);
      returns = adv + ro.values.slice(0, 0, T);
      adv = (adv - adv.mean()) / (adv.std() + 1e-5);
    }
    const torch::Tensor goal_table = torch::stack(ro.goals);
    const PpoCoefficients coef{p_.clip, p_.value_coef, p_.entropy_coef};
    const int64_t per = B / p_.minibatches;
    const int64_t S = p_.shape.size;
    for (int epoch = 0; epoch < p_.ppo_epochs; ++epoch) {
      const torch::Tensor order = torch::randperm(B, torch::kInt64);
      for (int m = 0; m < p_.minibatches; ++m) {
        const torch::Tensor idx = order.slice(0, m * per, (m + 1) * per);
        const auto t_encode = learn::Clock::now();
        const torch::Tensor frames = ro.frames.slice(0, 0, T).index_select(1, idx).reshape({T * per, 4, S, S});
        const torch::Tensor femb = net_->encode(frames).view({T, per, -1});
        const torch::Tensor gi = ro.goal_index.slice(0, 0, T).index_select(1, idx);
        const torch::Tensor gemb = net_->encode(goal_table).index_select(0, gi.reshape({-1})).view({T, per, -1});
        const auto t_recurrent = learn::Clock::now();
        timing_.update_encode += std::chrono::duration<double>(t_recurrent - t_encode).count();
        auto [logits, values] = net_->unroll(femb, gemb, ro.previous.slice(0, 0, T).index_select(1, idx),
                                             ro.masks.slice(0, 0, T).index_select(1, idx), ro.h0.index_select(0, idx));
        const PpoTerms terms =
            ppoLoss(logits, ro.actions.index_select(1, idx), ro.log_probs.index_select(1, idx), values,
                    ro.values.slice(0, 0, T).index_select(1, idx), adv.index_select(1, idx),
                    returns.index_select(1, idx), coef);
        const auto t_backward = learn::Clock::now();
        timing_.update_recurrent += std::chrono::duration<double>(t_backward - t_recurrent).count();
        optimizer_->zero_grad();
        terms.total.backward();
        torch::nn::utils::clip_grad_norm_(net_->parameters(), p_.max_grad_norm);
        optimizer_->step();
        timing_.update_backward += learn::secondsSince(t_backward);
        last_entropy_ = terms.entropy.item<double>();
      }
    }
    // The next rollout starts where this one ended.
    ro.frames[0].copy_(ro.frames[T]);
    ro.previous[0].copy_(ro.previous[T]);
    ro.masks[0].copy_(ro.masks[T]);
    timing_.update += learn::secondsSince(t0);
  }

  std::pair<double, double> windowMeans() const {
    if (window_.empty()) return {0.0, 0.0};
    double ret = 0.0, success = 0.0;
    for (const EpisodeStat& e : window_) {
      ret += e.ret;
      success += e.success ? 1.0 : 0.0;
    }
    return {ret / static_cast<double>(window_.size()), success / static_cast<double>(window_.size())};
  }

  void progress(long long start_steps, learn::Clock::time_point t0, bool last) {
    static const bool tty = ::isatty(2) != 0;
    const double elapsed = learn::secondsSince(t0);
    if (!last && !tty && elapsed - last_print_ < 10.0) return;
    last_print_ = elapsed;
    const double rate = static_cast<double>(steps_ - start_steps) / std::max(elapsed, 1e-9);
    const auto [ret, success] = windowMeans();
    const double eta = rate > 0 ? static_cast<double>(std::max(0LL, p_.steps - steps_)) / rate : NAN;
    std::fprintf(stderr, "%sddppo: %lld/%lld steps (%.1f%%), %.0f steps/s, return %.2f, success %.1f%% (last %zu), "
                 "entropy %.2f, ETA %s%s",
                 tty ? "\r" : "", steps_, p_.steps, 100.0 * static_cast<double>(steps_) / static_cast<double>(p_.steps),
                 rate, ret, 100.0 * success, window_.size(), last_entropy_, shortDuration(eta).c_str(),
                 tty && !last ? "" : "\n");
  }

  void checkpoint() {
    const fs::path root = out_ / "checkpoints";
    const std::string name = checkpointName(steps_);
    const fs::path final_dir = root / name, tmp = root / (name + ".tmp");
    std::error_code ec;
    fs::remove_all(tmp, ec);
    fs::create_directories(tmp, ec);
    if (ec) fail("cannot create '{}': {}", tmp.string(), ec.message());
    learn::saveTrainingArchive(tmp / "checkpoint.pt", *net_, *optimizer_);
    nlohmann::json window = nlohmann::json::array();
    for (const EpisodeStat& e : window_) window.push_back({e.ret, e.success, e.spl});
    const nlohmann::json state = {{"steps", steps_},        {"updates", updates_},
                                  {"episodes", episodes_},  {"wall_seconds", wallSeconds()},
                                  {"settings", settings()}, {"window", window}};
    writeFileAtomic((tmp / "state.json").string(), state.dump(2) + "\n");
    fs::remove_all(final_dir, ec);
    fs::rename(tmp, final_dir, ec);
    if (ec) fail("cannot rename '{}' to '{}': {}", tmp.string(), final_dir.string(), ec.message());
    for (const auto& e : fs::directory_iterator(root, ec))  // only the newest is kept
      if (e.path().filename() != name) fs::remove_all(e.path(), ec);
    learn::saveModule(*net_, out_ / "policy.pt");
    writeManifest();
  }

  double wallSeconds() const { return wall_before_ + learn::secondsSince(session_start_); }

  void writeManifest() const {
    const auto [ret, success] = windowMeans();
    const nlohmann::json m = {
        {"kind", "ddppo"},
        {"format", 1},
        {"shape", policyShapeJson(p_.shape)},
        {"preset", ddppoPresetJson(p_)},
        {"seed", r_.seed},
        {"weights_fnv1a64", fileFnv1aHex((out_ / "policy.pt").string())},
        {"steps_trained", steps_},
        {"updates", updates_},
        {"complete", steps_ >= p_.steps},
        {"frames_seen", steps_},
        {"training_episodes_finished", episodes_},
        {"train_window", {{"episodes", window_.size()}, {"mean_return", ret}, {"success", success}}},
        {"deviations_from_paper",
         {{"preset", learn::deviationsFromPaper(ddppoPresetJson(ddppoPreset("paper")), ddppoPresetJson(p_), "preset")},
          {"method", methodDeviations()}}},
        {"data",
         {{"episodes", pathName(r_.episodes_dir)},
          {"training_episodes", train_.size()},
          {"validation", r_.val_episodes.empty() ? std::string() : pathName(r_.val_episodes)},
          {"validation_episodes", val_.size()}}},
        {"train_seconds", wallSeconds()},
        {"git_revision", r_.provenance.value("git_revision", std::string("unknown"))},
        {"provenance", r_.provenance}};
    writeFileAtomic((out_ / "model.json").string(), m.dump(2) + "\n");
  }

  /// A curve point at the checkpoint nearest each multiple of eval_every
  /// (segments need not divide it), and at the run's last; none twice.
  void maybeEvaluate() {
    if (val_.empty()) return;
    std::vector<CurveRow> rows = readCurve(out_ / "curve.csv");
    const long long last = rows.empty() ? 0 : rows.back().steps;
    if (last >= steps_) return;
    const long long half = steps_per_update_ * updates_per_segment_ / 2;
    const bool due = (steps_ + half) / p_.eval_every > (last + half) / p_.eval_every || steps_ >= p_.steps;
    if (!due) return;
    const auto t0 = learn::Clock::now();
    agents::AgentRegistry registry;
    registry.add(describeDdppoAgent(&loadDdppoModel, (out_ / "model.json").string()));
    const agents::AgentSpec spec = registry.resolve("ddppo", fmt::format("torch_threads: {}", torch_threads_));
    eval::EvalRequest q;
    q.episodes = val_;
    q.threads = r_.threads;
    q.batch = 4;
    q.cache = cache_;
    double success = 0.0, spl = 0.0;
    size_t n = 0;
    std::mutex m;
    q.on_result = [&](const metrics::EpisodeResult& e) {
      std::lock_guard<std::mutex> lock(m);
      success += e.success ? 1.0 : 0.0;
      spl += e.spl;
      ++n;
    };
    eval::runEvaluation(spec, q);
    learn::configureTorchThreads(torch_threads_);  // the agent set its own
    const auto [ret, train_success] = windowMeans();
    CurveRow row;
    row.steps = steps_;
    row.hours = wallSeconds() / 3600.0;
    row.success = n ? success / static_cast<double>(n) : 0.0;
    row.spl = n ? spl / static_cast<double>(n) : 0.0;
    row.episodes = n;
    row.train_success = train_success;
    row.train_return = ret;
    rows.push_back(row);
    writeCurve(out_ / "curve.csv", rows);
    timing_.evaluation += learn::secondsSince(t0);
    std::fprintf(stderr, "ddppo: validation at %lld steps: success %.1f%%, SPL %.3f over %zu episodes (%.0f s)\n",
                 steps_, 100.0 * row.success, row.spl, n, learn::secondsSince(t0));
  }

  const DdppoTrainRequest& r_;
  DdppoPreset p_;
  fs::path out_;
  std::vector<eval::EvalEpisode> train_, val_;
  int torch_threads_ = 1;
  DdppoNet net_;
  std::unique_ptr<torch::optim::Adam> optimizer_;
  std::shared_ptr<eval::SceneCache> cache_;
  std::unique_ptr<eval::VectorEnv> env_;
  std::unique_ptr<Rollout> ro_;
  torch::Tensor h_;
  std::vector<torch::Tensor> current_goals_;
  long long steps_ = 0, updates_ = 0, episodes_ = 0;
  long long steps_per_update_ = 1, updates_per_segment_ = 1;
  std::deque<EpisodeStat> window_;
  DdppoTiming timing_;
  double wall_before_ = 0.0, last_print_ = -1e9, last_entropy_ = 0.0;
  learn::Clock::time_point session_start_ = learn::Clock::now();
};

}  // namespace

DdppoTrainResult trainDdppo(const DdppoTrainRequest& request) { return DdppoRun(request).run(); }

}  // namespace navbench::ddppo
