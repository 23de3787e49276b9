#include "agents/nrns/train/NrnsData.h"

#include "core/Error.h"
#include "nav/NavigableSpace.h"

#include <cstring>

namespace navbench::nrns {

std::vector<std::vector<WalkNode>> walkNodes(const demos::DemoFrames& data, const std::vector<float>& features,
                                             size_t dim, const WalkDataConfig& c) {
  if (features.size() != data.size() * dim)
    fail("NRNS walks: {} features for {} decisions of {} floats", features.size(), data.size(), dim);
  std::vector<std::vector<WalkNode>> walks(data.trajectories().size());
  std::vector<size_t> decisions;  // every node's decision index
  std::vector<std::pair<size_t, size_t>> slot;  // its (walk, node)
  size_t first = 0;
  for (size_t k = 0; k < data.trajectories().size(); ++k) {
    const size_t n = data.trajectories()[k].decisions.size();
    // The odometry's reading at every step of the walk.
    std::vector<sim::Pose> read(n);
    sim::PoseOdometry odometry;
    for (size_t i = 0; i < n; ++i) {
      const sim::Pose& truth = data.decision(first + i).pose;
      if (i == 0)
        odometry.reset(c.pose_noise, truth, c.seed + 0x9e3779b97f4a7c15ull * (k + 1));
      else
        odometry.advance(truth);
      read[i] = odometry.estimate();
    }
    for (size_t step : nodeSteps(n, c.node_every)) {
      WalkNode node;
      node.true_pose = data.decision(first + step).pose;
      node.pose = read[step];
      node.feature.assign(features.begin() + (first + step) * dim, features.begin() + (first + step + 1) * dim);
      slot.push_back({k, walks[k].size()});
      walks[k].push_back(std::move(node));
      decisions.push_back(first + step);
    }
    first += n;
  }
  EgoMapConfig ego = c.ego;
  ego.camera_height_m = data.cameraHeight();
  // Rendered by decision, in node order: the k-th frame served is node k's.
  std::vector<std::vector<size_t>> byDecision;
  for (size_t i = 0; i < decisions.size(); i += 64)
    byDecision.emplace_back(decisions.begin() + i, decisions.begin() + std::min(decisions.size(), i + 64));
  demos::FramePrefetcher loader(data, byDecision, c.depth_width, c.depth_height, std::max(1, c.workers));
  ImageBatch b;
  size_t at = 0;
  const size_t plane = static_cast<size_t>(c.depth_width) * static_cast<size_t>(c.depth_height);
  while (loader.next(b)) {
    for (size_t k = 0; k < b.count(); ++k, ++at) {
      cv::Mat depth(c.depth_height, c.depth_width, CV_32F);
      std::memcpy(depth.data, &b.rgbd[(4 * k + 3) * plane], plane * sizeof(float));
      const auto [walk, node] = slot[at];
      walks[walk][node].ghosts = ghostsOf(egocentricMap(depth, ego), ego.cell_m, c.ghosts);
    }
    if (c.progress) c.progress(at, decisions.size());
  }
  if (at != decisions.size()) fail("NRNS walks: {} depth frames for {} nodes", at, decisions.size());
  return walks;
}

std::map<std::string, std::shared_ptr<const nav::Geodesic>> homeGeodesics(const demos::DemoFrames& data) {
  std::map<std::string, std::shared_ptr<const nav::Geodesic>> out;
  for (const auto& [id, home] : data.scenes())
    out[id] = std::make_shared<const nav::Geodesic>(nav::NavigableSpace::build(*home.scene));
  return out;
}

namespace {

const nav::Geodesic& geodesicOf(const std::map<std::string, std::shared_ptr<const nav::Geodesic>>& g,
                                const std::string& scene) {
  const auto it = g.find(scene);
  if (it == g.end()) fail("NRNS data: no geodesic for home '{}'", scene);
  return *it->second;
}

}  // namespace

std::vector<GraphSample> graphSamples(const demos::DemoFrames& data, const std::vector<std::vector<WalkNode>>& walks,
                                      const std::map<std::string, std::shared_ptr<const nav::Geodesic>>& geodesics,
                                      const TopoGraphConfig& graph) {
  std::vector<GraphSample> out;
  for (size_t k = 0; k < walks.size(); ++k) {
    const demos::Trajectory& t = data.trajectories().at(k);
    if (!t.goal) fail("NRNS data: trajectory {} ('{}') has no goal", k, t.scene_id);
    const nav::Geodesic& geo = geodesicOf(geodesics, t.scene_id);
    const Eigen::Vector3f goal = t.goal->pose.position;
    for (GraphSample& s : walkSamples(walks[k], [&](const Eigen::Vector3f& p) { return geo.distance(p, goal); }, graph)) {
      s.goal = k;
      out.push_back(std::move(s));
    }
  }
  return out;
}

std::vector<PairSample> pairSamples(const demos::DemoFrames& data,
                                    const std::map<std::string, std::shared_ptr<const nav::Geodesic>>& geodesics,
                                    size_t every) {
  if (every == 0) fail("NRNS pairs: every must be >= 1");
  std::vector<PairSample> out;
  size_t first = 0;
  for (size_t k = 0; k < data.trajectories().size(); ++k) {
    const demos::Trajectory& t = data.trajectories()[k];
    if (!t.goal) fail("NRNS data: trajectory {} ('{}') has no goal", k, t.scene_id);
    const nav::Geodesic& geo = geodesicOf(geodesics, t.scene_id);
    for (size_t i = 0; i < t.decisions.size(); i += every) {
      const sim::Pose& view = t.decisions[i].pose;
      out.push_back({first + i, k, PairSample::kWalkGoal,
                     pairLabel(view, t.goal->pose, geo.distance(view.position, t.goal->pose.position))});
    }
    first += t.decisions.size();
  }
  return out;
}

std::vector<PairSample> walkPairs(const demos::DemoFrames& data,
                                  const std::map<std::string, std::shared_ptr<const nav::Geodesic>>& geodesics,
                                  size_t every) {
  std::vector<PairSample> out = pairSamples(data, geodesics, every);
  size_t first = 0;
  for (size_t k = 0; k < data.trajectories().size(); ++k) {
    const demos::Trajectory& t = data.trajectories()[k];
    const nav::Geodesic& geo = geodesicOf(geodesics, t.scene_id);
    for (size_t i = 0; i < t.decisions.size(); i += every)
      for (size_t j = i + every; j < t.decisions.size(); j += every) {
        const sim::Pose& view = t.decisions[i].pose;
        const sim::Pose& goal = t.decisions[j].pose;
        out.push_back({first + i, k, first + j, pairLabel(view, goal, geo.distance(view.position, goal.position))});
      }
    first += t.decisions.size();
  }
  return out;
}

}  // namespace navbench::nrns
