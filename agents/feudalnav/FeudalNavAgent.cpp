// The `feudalnav` agent's model and per-episode state (FeudalNavAgent.h).
#include "agents/feudalnav/FeudalNavAgent.h"

#include "agents/ClickRule.h"
#include "agents/DetWorker.h"
#include "agents/feudalnav/FeudalNavManifest.h"
#include "agents/feudalnav/FeudalNavNets.h"
#include "agents/feudalnav/GoalMatch.h"
#include "agents/feudalnav/HlmManifest.h"
#include "agents/feudalnav/HlmModel.h"
#include "learn/LatentEncoder.h"
#include "agents/feudalnav/KeypointClusters.h"
#include "learn/TorchIo.h"
#include "agents/feudalnav/WayNetManifest.h"
#include "agents/feudalnav/WayNetView.h"
#include "core/Error.h"
#include "core/Protocol.h"
#include "learn/TorchThreads.h"

#include <opencv2/imgproc.hpp>
#include <torch/torch.h>

#include <algorithm>
#include <cstdio>
#include <deque>
#include <utility>
#include <random>
#include <filesystem>

namespace navbench::feudalnav {

namespace fs = std::filesystem;

namespace {

// Waypoints are in pixels of the protocol's default frame (640x480), the
// frame the demonstrations' clicks were made in.
constexpr double kClickWidth = kProtocol.width, kClickHeight = kProtocol.height;
constexpr int kClusterWindow = 24;  // C: an observation is matched against the newest centres only

class FeudalNavModel;

/// One episode's state.
class FeudalNavState final : public agents::Agent {
 public:
  explicit FeudalNavState(const FeudalNavModel& model);
  void reset(const agents::EpisodeStart& start) override;
  sim::Action act(const agents::StepObservation& obs) override;

  const FeudalNavModel& model;
  std::optional<MemoryProxyMap> map;
  std::deque<std::vector<float>> frames;  // WayNet-size frames, newest first (at most 3)
  std::vector<float> encoder_frame;       // at the encoder's size
  std::vector<float> goal_feature;
  perception::Features goal;
  cv::Mat goal_depth;                     // posecheck: the goal view's depth
  std::vector<sim::Action> pending;       // Det's second action
  long decisions = 0;                     // since reset
  bool confirming = false;                // confirm: the last check passed the stop rule
  int turns = 0;                          // turns in a row
  sim::Action last = sim::Action::Stop;   // the previous action
  // C: the episode's online clusters (centres' keypoints, newest last).
  std::vector<perception::Features> centres;
  std::vector<int> centre_ids;
  cv::Mat crop, view;                     // map view scratch
  // The component oracles' ground truth (null for FeudalNav itself).
  agents::PrivilegedInfo* privileged = nullptr;
  Protocol protocol;
  std::mt19937_64 rng;                    // the oracle click rule's draws, seeded per episode
};

class FeudalNavModel final : public agents::AgentModel {
 public:
  explicit FeudalNavModel(const FeudalNavOptions& o) : options(o) {
    learn::configureTorchThreads(o.torch_threads);
    const fs::path dir = fs::path(o.model).parent_path();
    const FeudalNavManifest m = readFeudalNavManifest(o.model);
    try {
      goal = m.goal;
      const fs::path hlm = dir / m.hlm;
      const std::string hlm_json = (hlm / "model.json").string();
      const HlmManifest hm = readHlmManifest(hlm_json);
      encoder = learn::loadLatentEncoder(hlm.string(), "smog", o.torch_threads);
      imitator = loadIsomapImitator(hlm.string(), o.torch_threads);
      if (!hm.mpm) fail("{}: missing field 'config.mpm' (WayNet learned on its map)", hlm_json);
      mpm = *hm.mpm;
      if (o.map) mpm.variant = *o.map;
      cluster_alpha = hm.cluster_alpha.value_or(cluster_alpha);
      const std::string name = wayNetDirName(o.map, o.waynet);
      const fs::path wdir = dir / name;
      if (!fs::exists(wdir / "model.json"))
        fail("FeudalNav model '{}' has no {}: train it with `navbench train feudalnav --waynets {} --resume`",
             dir.string(), name, name.substr(7));
      waynet_preset = readWayNetManifest((wdir / "model.json").string()).preset;
      waynet = WayNet(o.waynet, waynet_preset);
      learn::loadModule(*waynet, wdir / "waynet.pt");
      waynet->eval();
      if (o.worker == WorkerKind::Cl) {
        const fs::path kdir = dir / m.worker;
        worker_preset = readWorkerManifest((kdir / "model.json").string()).preset;
        worker = WorkerNet(worker_preset);
        learn::loadModule(*worker, kdir / "worker.pt");
        worker->eval();
      }
    } catch (const nlohmann::json::exception& e) {
      fail("'{}': malformed FeudalNav manifest: {}", o.model, e.what());
    }
    if (o.pose_check && !(goal.pose_stop_m > 0.0))
      fail("FeudalNav model '{}' has no goal pose_stop_m for feudalnav+posecheck: calibrate it with "
           "scripts/recalibrate-goal.sh", o.model);
    matcher.emplace(goalMatcherConfig(goal));
    perception::KeypointMatcherConfig cc;  // the clusters' matcher: ORB at 320x240, as clusters.json was made
    cluster_matcher.emplace(cc);
  }

  std::unique_ptr<agents::Agent> newAgent() const override { return std::make_unique<FeudalNavState>(*this); }
  void actBatch(const std::vector<agents::Agent*>& agents, const std::vector<agents::StepObservation>& obs,
                std::vector<sim::Action>& actions, std::vector<std::string>& errors) const override {
    decide(agents, obs, actions, errors);
    for (size_t i = 0; i < agents.size(); ++i) {
      auto& s = static_cast<FeudalNavState&>(*agents[i]);
      const auto clear = [&] { return agents::detWindowDepth(obs[i].depth) > agents::DetWorkerConfig{}.min_clearance; };
      if (errors[i].empty() && options.no_reversal &&
          ((actions[i] == sim::Action::TurnLeft && s.last == sim::Action::TurnRight) ||
           (actions[i] == sim::Action::TurnRight && s.last == sim::Action::TurnLeft))) {
        actions[i] = clear() ? sim::Action::MoveForward : s.last;
        s.pending.clear();
      }
      s.last = actions[i];
      const bool turn = actions[i] == sim::Action::TurnLeft || actions[i] == sim::Action::TurnRight;
      if (!errors[i].empty() || !turn) {
        s.turns = 0;
        continue;
      }
      if (options.max_turns > 0 && ++s.turns > options.max_turns && clear()) {
        actions[i] = sim::Action::MoveForward;
        s.last = actions[i];
        s.pending.clear();
        s.turns = 0;
      }
    }
    if (options.oracle_stop) oracleStops(agents, actions, errors);
  }
  /// The oracle stop: STOP at the first step within the success radius.
  void oracleStops(const std::vector<agents::Agent*>& agents, std::vector<sim::Action>& actions,
                   std::vector<std::string>& errors) const {
    for (size_t i = 0; i < agents.size(); ++i) {
      auto& s = static_cast<FeudalNavState&>(*agents[i]);
      if (!errors[i].empty() || !(s.privileged->euclideanToGoal() <= s.protocol.success_radius_m)) continue;
      actions[i] = sim::Action::Stop;
      s.last = actions[i];
      s.pending.clear();
    }
  }
  /// The oracle waypoint's rule: the demonstrations' clicks without their noise.
  static const agents::ClickRuleConfig& oracleClickRule() {
    static const agents::ClickRuleConfig rule = [] {
      agents::ClickRuleConfig c;
      c.noise_px = 0.0;
      return c;
    }();
    return rule;
  }
  /// One decision for every agent without a pending action, in phases:
  /// frames, features, then per agent the map and the goal check, WayNet
  /// (batched) for those the goal neither stopped nor steered, the worker.
  void decide(const std::vector<agents::Agent*>& agents, const std::vector<agents::StepObservation>& obs,
              std::vector<sim::Action>& actions, std::vector<std::string>& errors) const;
  /// Pending (Det's second) actions into `actions`; for every other agent its
  /// frame joins the three WayNet frames and `enc_frames`. The deciders.
  std::vector<size_t> takeFrames(const std::vector<agents::Agent*>& agents, const std::vector<agents::StepObservation>& obs,
                                 std::vector<sim::Action>& actions, std::vector<std::string>& errors,
                                 std::vector<const float*>& enc_frames) const;
  /// The frame's keypoint cluster among the episode's recent centres (a new one if none matches).
  int clusterOf(FeudalNavState& s, const cv::Mat& rgb) const;
  enum class GoalCheck { None, Stop, Override };
  /// The goal check of every goal_every-th decision gated by latent distance:
  /// Stop, Override (`waypoint` set to the matched keypoints' mean) or None.
  GoalCheck checkGoal(FeudalNavState& s, const agents::StepObservation& o, const float* feature,
                      agents::Click& waypoint) const;
  /// WayNet's waypoints for `need_waynet`, one batch.
  void runWayNet(const std::vector<agents::Agent*>& agents, const std::vector<size_t>& need_waynet,
                 std::vector<agents::Click>& waypoint) const;
  /// The worker's actions for `acting` towards their waypoints (Cl batched).
  void runWorker(const std::vector<agents::Agent*>& agents, const std::vector<agents::StepObservation>& obs,
                 const std::vector<size_t>& acting, const std::vector<agents::Click>& waypoint,
                 std::vector<sim::Action>& actions, std::vector<std::string>& errors) const;

  /// The features of frames (count x 4 x H x W at the encoder's size).
  void encode(const std::vector<const float*>& frames, std::vector<float>& out) const {
    ImageBatch b;
    b.width = encoder->width();
    b.height = encoder->height();
    const size_t size = static_cast<size_t>(4 * b.width * b.height);
    b.samples.resize(frames.size());
    b.rgbd.resize(frames.size() * size);
    for (size_t k = 0; k < frames.size(); ++k) std::copy_n(frames[k], size, b.rgbd.begin() + static_cast<std::ptrdiff_t>(k * size));
    encoder->encode(b, out);  // stateless forward: safe from many workers
  }
  /// `memo` (may be null): the frame's keypoints when a wrapper described them.
  perception::Features describeForGoal(const cv::Mat& rgb, FrameMemo* memo = nullptr) const {
    if (rgb.cols == goal.match_width && rgb.rows == goal.match_height) return perception::describeShared(*matcher, rgb, memo);
    cv::Mat resized;
    cv::resize(rgb, resized, cv::Size(goal.match_width, goal.match_height), 0, 0, cv::INTER_AREA);
    return perception::describeShared(*matcher, resized, memo);
  }
  perception::Features describeForClusters(const cv::Mat& rgb) const {
    cv::Mat resized;
    cv::resize(rgb, resized, cv::Size(320, 240), 0, 0, cv::INTER_AREA);
    return cluster_matcher->describe(resized);
  }

  FeudalNavOptions options;
  GoalConfig goal;
  MemoryProxyMapConfig mpm;
  double cluster_alpha = 0.35;
  WayNetPreset waynet_preset;
  WorkerPreset worker_preset;
  std::unique_ptr<learn::LatentEncoder> encoder;
  std::unique_ptr<IsomapImitator> imitator;
  mutable WayNet waynet{nullptr};    // eval-mode forward changes nothing: safe from many workers
  mutable WorkerNet worker{nullptr};
  std::optional<perception::KeypointMatcher> matcher, cluster_matcher;
};

FeudalNavState::FeudalNavState(const FeudalNavModel& m) : model(m) {
  if (m.options.map) map.emplace(m.mpm);
}

void FeudalNavState::reset(const agents::EpisodeStart& start) {
  const bool oracle = model.options.oracle_stop || model.options.oracle_waypoint;
  if (oracle && !start.privileged) fail("FeudalNav's component oracles need privileged information; none was given");
  privileged = oracle ? start.privileged : nullptr;
  protocol = start.protocol;
  rng.seed(start.seed);
  if (map) map->reset();
  frames.clear();
  pending.clear();
  decisions = 0;
  confirming = false;
  turns = 0;
  last = sim::Action::Stop;
  centres.clear();
  centre_ids.clear();
  goal = model.describeForGoal(start.goal.rgb);
  if (model.options.pose_check) goal_depth = start.goal.depth.clone();
  encoder_frame.resize(static_cast<size_t>(4 * model.encoder->width() * model.encoder->height()));
  frameFromImages(start.goal.rgb, start.goal.depth, model.encoder->width(), model.encoder->height(),
                  encoder_frame.data());
  model.encode({encoder_frame.data()}, goal_feature);
}

sim::Action FeudalNavState::act(const agents::StepObservation& obs) {
  std::vector<sim::Action> actions(1);
  std::vector<std::string> errors(1);
  model.actBatch({this}, {obs}, actions, errors);
  if (!errors[0].empty()) fail("{}", errors[0]);
  return actions[0];
}

/// Det's actions for a waypoint, the first now and the second pending; a
/// waypoint the rule gives no action for (ahead but blocked, or low) turns
/// towards its side.
sim::Action detAction(FeudalNavState& s, const agents::Click& click, const cv::Mat& depth) {
  const agents::Click scaled{click.u * depth.cols / kClickWidth, click.v * depth.rows / kClickHeight};
  const agents::DetActions a = agents::detWorkerActions(scaled, depth);
  if (a.count == 0) return click.u < kClickWidth / 2 ? sim::Action::TurnLeft : sim::Action::TurnRight;
  if (a.count == 2) s.pending.push_back(a[1]);
  return a[0];
}

void FeudalNavModel::decide(const std::vector<agents::Agent*>& agents, const std::vector<agents::StepObservation>& obs,
                            std::vector<sim::Action>& actions, std::vector<std::string>& errors) const {
  c10::InferenceMode inference;  // no autograd bookkeeping per op (the same kernels: the same numbers)
  std::vector<const float*> enc_frames;
  const std::vector<size_t> deciders = takeFrames(agents, obs, actions, errors, enc_frames);
  if (deciders.empty()) return;
  std::vector<float> features, xy;
  encode(enc_frames, features);
  imitator->project(features.data(), deciders.size(), xy);
  // Map and goal per decider; WayNet for those the goal did not stop or steer.
  std::vector<size_t> need_waynet;
  std::vector<agents::Click> waypoint(agents.size());
  std::vector<char> decided(agents.size(), 0);
  for (size_t k = 0; k < deciders.size(); ++k) {
    const size_t i = deciders[k];
    auto& s = static_cast<FeudalNavState&>(*agents[i]);
    try {
      const Eigen::Vector2f q(xy[2 * k], xy[2 * k + 1]);
      if (s.map) s.map->add(q, mpm.variant == MpmVariant::Clusters ? clusterOf(s, obs[i].rgb) : -1);
      const float* feature = features.data() + k * static_cast<size_t>(encoder->dimension());
      switch (checkGoal(s, obs[i], feature, waypoint[i])) {
        case GoalCheck::Stop:
          actions[i] = sim::Action::Stop;
          decided[i] = 1;
          continue;
        case GoalCheck::Override:
          continue;
        case GoalCheck::None:
          break;
      }
      if (s.map) mapView(*s.map, q, waynet_preset, s.crop, s.view);
      need_waynet.push_back(i);
    } catch (const std::exception& e) {
      errors[i] = e.what();
      decided[i] = 1;
    }
  }
  if (options.oracle_waypoint) {
    for (size_t i : need_waynet) {
      auto& s = static_cast<FeudalNavState&>(*agents[i]);
      try {
        waypoint[i] = agents::pathClick(s.privileged->shortestPathToGoal(), s.privileged->pose(),
                                        s.protocol.camera_height_m, obs[i].depth, oracleClickRule(), s.rng);
      } catch (const std::exception& e) {
        errors[i] = e.what();
        decided[i] = 1;
      }
    }
  } else {
    runWayNet(agents, need_waynet, waypoint);
  }
  std::vector<size_t> acting;
  for (size_t i : deciders)
    if (!decided[i]) acting.push_back(i);
  runWorker(agents, obs, acting, waypoint, actions, errors);
}

std::vector<size_t> FeudalNavModel::takeFrames(const std::vector<agents::Agent*>& agents,
                                               const std::vector<agents::StepObservation>& obs,
                                               std::vector<sim::Action>& actions, std::vector<std::string>& errors,
                                               std::vector<const float*>& enc_frames) const {
  const int W = waynet_preset.width, H = waynet_preset.height;
  const size_t frame_size = static_cast<size_t>(4 * W * H);
  const bool same_size = encoder->width() == W && encoder->height() == H;
  std::vector<size_t> deciders;
  for (size_t i = 0; i < agents.size(); ++i) {
    auto& s = static_cast<FeudalNavState&>(*agents[i]);
    if (!s.pending.empty()) {
      actions[i] = s.pending.front();
      s.pending.erase(s.pending.begin());
      continue;
    }
    try {
      // The oldest of the three frames' buffer takes the newest (no allocation after the first decision).
      std::vector<float> f;
      if (s.frames.size() == 3) {
        f = std::move(s.frames.back());
        s.frames.pop_back();
      }
      f.resize(frame_size);
      frameFromImages(obs[i].rgb, obs[i].depth, W, H, f.data());
      s.frames.push_front(std::move(f));
      while (s.frames.size() < 3) s.frames.push_back(s.frames.front());  // the first decision repeats its frame
      if (!same_size) frameFromImages(obs[i].rgb, obs[i].depth, encoder->width(), encoder->height(), s.encoder_frame.data());
      enc_frames.push_back(same_size ? s.frames.front().data() : s.encoder_frame.data());
      deciders.push_back(i);
    } catch (const std::exception& e) {
      errors[i] = e.what();
    }
  }
  return deciders;
}

int FeudalNavModel::clusterOf(FeudalNavState& s, const cv::Mat& rgb) const {
  const perception::Features f = describeForClusters(rgb);
  double best = -1.0;
  int cluster = -1;
  const size_t first = s.centres.size() > kClusterWindow ? s.centres.size() - kClusterWindow : 0;
  for (size_t c = first; c < s.centres.size(); ++c) {
    const double conf = cluster_matcher->match(f, s.centres[c], cluster_alpha).confidence;
    if (conf >= cluster_alpha && conf > best) {
      best = conf;
      cluster = s.centre_ids[c];
    }
  }
  if (cluster < 0) {
    cluster = s.map->clusters();
    s.centres.push_back(f);
    s.centre_ids.push_back(cluster);
  }
  return cluster;
}

FeudalNavModel::GoalCheck FeudalNavModel::checkGoal(FeudalNavState& s, const agents::StepObservation& o,
                                                    const float* feature, agents::Click& waypoint) const {
  double dot = 0.0;
  for (int d = 0; d < encoder->dimension(); ++d)
    dot += static_cast<double>(feature[d]) * s.goal_feature[static_cast<size_t>(d)];
  const bool scheduled = s.decisions++ % options.goal_every == 0;
  const bool confirming = std::exchange(s.confirming, false);
  if (!(scheduled || confirming) || !(1.0 - dot <= goal.gate)) return GoalCheck::None;  // NaN: no check
  FrameMemo* memo = o.memo.get();
  const GoalEvidence e = goalEvidence(*matcher, describeForGoal(o.rgb, memo), o.depth, s.goal, goal,
                                      std::min(goal.alpha_k, goal.alpha_m), memo);
  const bool stops = goalStops(e, goal) &&
                     (!options.pose_check || goalPoseDistance(*matcher, describeForGoal(o.rgb, memo), o.depth, s.goal,
                                                              s.goal_depth, goal, s.protocol.hfov_deg, memo) <=
                                                 goal.pose_stop_m);
  if (options.confirm && stops && !confirming) {
    s.confirming = true;  // steer toward the match and look again next decision
  } else if (!options.oracle_stop && !options.no_stop && stops) {
    return GoalCheck::Stop;  // the oracle stops instead; nostop never
  } else if (!goalOverrides(e, goal)) {
    return GoalCheck::None;
  }
  waypoint = {e.mean_point.x * kClickWidth / goal.match_width, e.mean_point.y * kClickHeight / goal.match_height};
  return GoalCheck::Override;
}

void FeudalNavModel::runWayNet(const std::vector<agents::Agent*>& agents, const std::vector<size_t>& need_waynet,
                               std::vector<agents::Click>& waypoint) const {
  if (need_waynet.empty()) return;
  const int W = waynet_preset.width, H = waynet_preset.height;
  const int channels = wayNetChannels(options.waynet);
  std::vector<float> input(need_waynet.size() * static_cast<size_t>(channels * W * H));
  for (size_t k = 0; k < need_waynet.size(); ++k) {
    auto& s = static_cast<FeudalNavState&>(*agents[need_waynet[k]]);
    const float* f[3] = {s.frames[0].data(), s.frames[1].data(), s.frames[2].data()};
    packWayNetInput(options.waynet, f, s.view, W, H, input.data() + k * static_cast<size_t>(channels * W * H));
  }
  const torch::Tensor pred =
      waynet->forward(torch::from_blob(input.data(), {static_cast<int64_t>(need_waynet.size()), channels, H, W}))
          .contiguous();
  const float* p = pred.data_ptr<float>();
  for (size_t k = 0; k < need_waynet.size(); ++k)
    waypoint[need_waynet[k]] = {p[2 * k] * kClickWidth, p[2 * k + 1] * kClickHeight};
}

void FeudalNavModel::runWorker(const std::vector<agents::Agent*>& agents, const std::vector<agents::StepObservation>& obs,
                               const std::vector<size_t>& acting, const std::vector<agents::Click>& waypoint,
                               std::vector<sim::Action>& actions, std::vector<std::string>& errors) const {
  if (options.worker == WorkerKind::Det) {
    for (size_t i : acting) {
      try {
        actions[i] = detAction(static_cast<FeudalNavState&>(*agents[i]), waypoint[i], obs[i].depth);
      } catch (const std::exception& e) {
        errors[i] = e.what();
      }
    }
    return;
  }
  if (acting.empty()) return;
  const int W = waynet_preset.width, H = waynet_preset.height;
  const size_t dsize = static_cast<size_t>(worker_preset.depth_width * worker_preset.depth_height);
  std::vector<float> depth(acting.size() * dsize), wp(2 * acting.size());
  for (size_t k = 0; k < acting.size(); ++k) {
    auto& s = static_cast<FeudalNavState&>(*agents[acting[k]]);
    packWorkerDepth(s.frames.front().data() + 3 * static_cast<size_t>(W * H), W, H, worker_preset, depth.data() + k * dsize);
    wp[2 * k] = static_cast<float>(waypoint[acting[k]].u / kClickWidth);
    wp[2 * k + 1] = static_cast<float>(waypoint[acting[k]].v / kClickHeight);
  }
  const auto n = static_cast<int64_t>(acting.size());
  const torch::Tensor cls =
      worker->forward(torch::from_blob(depth.data(), {n, static_cast<int64_t>(dsize)}), torch::from_blob(wp.data(), {n, 2}))
          .argmax(1)
          .contiguous();
  const int64_t* c = cls.data_ptr<int64_t>();
  static constexpr sim::Action kActions[kWorkerClasses] = {sim::Action::MoveForward, sim::Action::TurnLeft,
                                                           sim::Action::TurnRight};
  for (size_t k = 0; k < acting.size(); ++k) actions[acting[k]] = kActions[c[k]];
}

}  // namespace

std::shared_ptr<const agents::AgentModel> loadFeudalNavModel(const FeudalNavOptions& options) {
  return std::make_shared<FeudalNavModel>(options);
}

}  // namespace navbench::feudalnav
