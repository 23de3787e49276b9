#include "agents/nrns/GraphTensors.h"

#include "core/Error.h"

#include <Eigen/Geometry>

namespace navbench::nrns {

namespace {

Eigen::Matrix4f matrixOf(const sim::Pose& p) {
  Eigen::Matrix4f m = Eigen::Matrix4f::Identity();
  m.block<3, 3>(0, 0) = Eigen::AngleAxisf(p.yaw, Eigen::Vector3f::UnitY()).toRotationMatrix();
  m.block<3, 1>(0, 3) = p.position;
  return m;
}

}  // namespace

std::vector<float> relativeTransform(const sim::Pose& a, const sim::Pose& b) {
  const Eigen::Matrix4f r = matrixOf(a).inverse() * matrixOf(b);
  std::vector<float> out(kEdgeFeatures);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) out[static_cast<size_t>(4 * i + j)] = r(i, j);
  return out;
}

GraphTensors graphTensors(const TopoGraph& graph, float ghost_feature) {
  GraphTensors t;
  const auto& explored = graph.explored();
  if (explored.empty()) return t;
  t.feature_dim = explored[0].feature.size();
  if (t.feature_dim == 0) fail("NRNS graph tensors: explored node 0 has no feature");
  for (size_t i = 0; i < explored.size(); ++i) {
    if (explored[i].feature.size() != t.feature_dim)
      fail("NRNS graph tensors: explored node {} has a {}-d feature, node 0 {}-d", i, explored[i].feature.size(),
           t.feature_dim);
    t.x.insert(t.x.end(), explored[i].feature.begin(), explored[i].feature.end());
  }
  t.explored = explored.size();
  std::vector<sim::Pose> poses;
  for (const ExploredNode& n : explored) poses.push_back(n.pose);
  std::vector<size_t> parent;
  for (size_t g = 0; g < graph.ghosts().size(); ++g) {
    const GhostNode& ghost = graph.ghosts()[g];
    if (!ghost.alive) continue;
    t.ghost_of_node.push_back(g);
    t.x.insert(t.x.end(), t.feature_dim, ghost_feature);
    sim::Pose p;
    p.position = ghost.position;
    p.yaw = ghost.heading;
    poses.push_back(p);
    parent.push_back(ghost.parent);
  }
  t.nodes = poses.size();
  const auto edge = [&](size_t from, size_t to) {
    t.edge_from.push_back(static_cast<int64_t>(from));
    t.edge_to.push_back(static_cast<int64_t>(to));
    const std::vector<float> r = relativeTransform(poses[from], poses[to]);
    t.edge_attr.insert(t.edge_attr.end(), r.begin(), r.end());
  };
  for (size_t i = 0; i < explored.size(); ++i)
    for (size_t j : explored[i].links) edge(i, j);  // each link is listed at both ends: both directions
  for (size_t k = 0; k < parent.size(); ++k) {
    edge(parent[k], t.explored + k);
    edge(t.explored + k, parent[k]);
  }
  return t;
}

}  // namespace navbench::nrns
