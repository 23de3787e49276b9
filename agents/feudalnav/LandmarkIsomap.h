#pragma once
// Landmark Isomap (de Silva & Tenenbaum 2003), FeudalNav's map of the
// training set: the 2-D coordinates the isomap imitator learns to predict
// from a frame's feature, and so the coordinates of the memory proxy map.
//  1. kNN graph on the features (Euclidean), symmetrised (i ~ j when either
//     is among the other's k nearest); edge weight = Euclidean distance.
//  2. Where the graph splits, components are joined by their shortest
//     inter-component edges (Boruvka rounds: each component's nearest
//     outside point), so every geodesic is finite.
//  3. m landmarks by farthest-point sampling in the graph metric from a
//     seeded first point: each new landmark is the point farthest from all
//     landmarks so far; its Dijkstra run is the distance row step 4 needs.
//  4. Classical MDS on the landmarks' squared geodesic distances Delta:
//     B = -1/2 J Delta J, the d largest eigenpairs (lambda_k, v_k).
//  5. Every point (landmarks included) by triangulation:
//     y_i = -1/2 L# (delta_i - mean_delta), L# rows v_k / sqrt(lambda_k),
//     delta_i its squared geodesic distances to the landmarks and mean_delta
//     the mean column of Delta.
//  6. Standardised: each output dimension to mean 0, standard deviation 1
//     over all points.
// Fitted once on a whole training set. A new point needs its geodesic
// distances to the landmarks, i.e. the graph; this file keeps no graph, so
// place() takes those distances and only the fitted set is embedded here
// (FeudalNav's imitator is what maps new frames).
#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace navbench::feudalnav {

struct LandmarkIsomapConfig {
  int neighbours = 10;   ///< k of the kNN graph, in [1, N - 1]
  int landmarks = 2000;  ///< m; clamped to N, fewer when the remaining points coincide with landmarks
  int dimensions = 2;    ///< d, the output dimensions, in [1, m - 1]
  uint64_t seed = 0;     ///< picks the first landmark (and the eigen solver's start vector)
  int threads = 0;       ///< kNN and triangulation threads, 0 = one per hardware thread; results do not depend on it
};

/// Wall seconds per stage, for benchmarks and logs.
struct LandmarkIsomapTimings {
  double knn = 0.0, joining = 0.0, landmarks = 0.0, mds = 0.0, placement = 0.0;
};

/// A fitted landmark Isomap of N points.
struct LandmarkIsomap {
  Eigen::MatrixXf embedding;          ///< N x d, standardised (mean 0, std 1 per column)
  std::vector<int> landmarks;         ///< m row indices into the features, in sampling order
  Eigen::MatrixXd pseudo_inverse;     ///< d x m, L#: row k = v_k / sqrt(lambda_k) (zero where lambda_k <= 0)
  Eigen::VectorXd mean_sq_distance;   ///< m, the mean column of Delta (squared geodesic distances)
  Eigen::VectorXd eigenvalues;        ///< d, lambda_k of B, largest first
  Eigen::RowVectorXd mean;            ///< d, raw coordinate means (embedding = (raw - mean) / scale)
  Eigen::RowVectorXd scale;           ///< d, raw coordinate standard deviations (1 where 0)
  int components = 1;                 ///< connected components of the kNN graph before joining
  int joining_edges = 0;              ///< edges added to join them
  size_t graph_edges = 0;             ///< undirected edges of the final graph
  LandmarkIsomapTimings seconds;

  /// Standardised coordinates (d) of a point given its squared geodesic
  /// distances (m, landmark order) to the landmarks. For a fitted point this
  /// reproduces its row of `embedding`. Throws navbench::Error on a wrong size.
  Eigen::VectorXf place(const Eigen::VectorXd& sq_distances) const;
};

/// Fits landmark Isomap to `features` (N x D, one point per row). Throws
/// navbench::Error naming the field for N < 2, D < 1, non-finite features or
/// a config value out of range, and when the landmarks' distances have no
/// positive eigenvalue (all points coincide).
LandmarkIsomap fitLandmarkIsomap(const Eigen::MatrixXf& features, const LandmarkIsomapConfig& config = {});

}  // namespace navbench::feudalnav
