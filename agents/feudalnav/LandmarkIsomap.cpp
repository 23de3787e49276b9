#include "agents/feudalnav/LandmarkIsomap.h"

#include "agents/feudalnav/TopEigenpairs.h"
#include "core/Error.h"
#include "core/ParallelFor.h"
#include "core/SeededRng.h"

#include <Eigen/Dense>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <numeric>
#include <queue>
#include <tuple>

namespace navbench::feudalnav {
namespace {

using Clock = std::chrono::steady_clock;
using RowMatrixXf = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
constexpr Eigen::Index kBlock = 256;  // rows per distance block: N x 256 floats (37 MB at N = 36k)
constexpr float kInf = std::numeric_limits<float>::infinity();

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// Calls visit(i, d2, worker) for every point i, d2 pointing at its N squared
// Euclidean distances to all points (|a|^2 + |b|^2 - 2 a.b, one matrix product
// per block of rows: brute force, but at BLAS speed).
template <typename Visit>
void scanDistances(const Eigen::MatrixXf& x, const Eigen::VectorXf& norms, int threads, Visit&& visit) {
  const Eigen::Index n = x.rows();
  const size_t blocks = static_cast<size_t>((n + kBlock - 1) / kBlock);
  std::vector<Eigen::MatrixXf> scratch(static_cast<size_t>(threads));
  parallelFor(blocks, threads, [&](size_t b, int worker) {
    const Eigen::Index r0 = static_cast<Eigen::Index>(b) * kBlock, rows = std::min(kBlock, n - r0);
    Eigen::MatrixXf& g = scratch[static_cast<size_t>(worker)];
    g.resize(n, rows);
    g.noalias() = x * x.middleRows(r0, rows).transpose();  // column r: dot products with point r0 + r
    for (Eigen::Index r = 0; r < rows; ++r) {
      const Eigen::Index i = r0 + r;
      float* d2 = g.col(r).data();
      for (Eigen::Index j = 0; j < n; ++j) d2[j] = std::max(0.0f, norms[i] + norms[j] - 2.0f * d2[j]);
      visit(i, static_cast<const float*>(d2), worker);
    }
  });
}

struct Edge {
  int u = 0, v = 0;  // u < v
  float w = 0.0f;    // Euclidean length
};

float edgeLength(const RowMatrixXf& xr, int a, int b) { return (xr.row(a) - xr.row(b)).norm(); }

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(int n) : parent(static_cast<size_t>(n)) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int a) {
    while (parent[static_cast<size_t>(a)] != a) a = parent[static_cast<size_t>(a)] = parent[static_cast<size_t>(parent[static_cast<size_t>(a)])];
    return a;
  }
  bool unite(int a, int b) {
    a = find(a), b = find(b);
    if (a == b) return false;
    parent[static_cast<size_t>(std::max(a, b))] = std::min(a, b);
    return true;
  }
};

// Compressed adjacency of the symmetric graph.
struct Graph {
  std::vector<int> offsets, targets;
  std::vector<float> weights;
};

Graph buildGraph(int n, std::vector<Edge>& edges) {
  std::sort(edges.begin(), edges.end(), [](const Edge& a, const Edge& b) { return a.u != b.u ? a.u < b.u : a.v < b.v; });
  edges.erase(std::unique(edges.begin(), edges.end(), [](const Edge& a, const Edge& b) { return a.u == b.u && a.v == b.v; }),
              edges.end());
  Graph g;
  g.offsets.assign(static_cast<size_t>(n) + 1, 0);
  for (const Edge& e : edges) ++g.offsets[static_cast<size_t>(e.u) + 1], ++g.offsets[static_cast<size_t>(e.v) + 1];
  for (size_t i = 0; i < static_cast<size_t>(n); ++i) g.offsets[i + 1] += g.offsets[i];
  g.targets.resize(edges.size() * 2);
  g.weights.resize(edges.size() * 2);
  std::vector<int> fill(g.offsets.begin(), g.offsets.end() - 1);
  for (const Edge& e : edges) {
    const size_t a = static_cast<size_t>(fill[static_cast<size_t>(e.u)]++), b = static_cast<size_t>(fill[static_cast<size_t>(e.v)]++);
    g.targets[a] = e.v, g.weights[a] = e.w;
    g.targets[b] = e.u, g.weights[b] = e.w;
  }
  return g;
}

// Dijkstra from `source` into dist (n floats). Heap keys pack (distance bits,
// node): non-negative floats order like their bit patterns.
void dijkstra(const Graph& g, int source, float* dist, std::vector<uint64_t>& heap) {
  const size_t n = g.offsets.size() - 1;
  std::fill(dist, dist + n, kInf);
  auto key = [](float d, int v) {
    uint32_t bits;
    std::memcpy(&bits, &d, sizeof bits);
    return (static_cast<uint64_t>(bits) << 32) | static_cast<uint32_t>(v);
  };
  heap.clear();
  dist[source] = 0.0f;
  heap.push_back(key(0.0f, source));
  while (!heap.empty()) {
    std::pop_heap(heap.begin(), heap.end(), std::greater<>());
    const uint64_t top = heap.back();
    heap.pop_back();
    const int u = static_cast<int>(top & 0xffffffffu);
    const uint32_t bits = static_cast<uint32_t>(top >> 32);
    float d;
    std::memcpy(&d, &bits, sizeof d);
    if (d > dist[u]) continue;  // stale entry
    for (int e = g.offsets[static_cast<size_t>(u)]; e < g.offsets[static_cast<size_t>(u) + 1]; ++e) {
      const int v = g.targets[static_cast<size_t>(e)];
      const float nd = d + g.weights[static_cast<size_t>(e)];
      if (nd < dist[v]) {
        dist[v] = nd;
        heap.push_back(key(nd, v));
        std::push_heap(heap.begin(), heap.end(), std::greater<>());
      }
    }
  }
}

// Joins the components of `sets` (count of them) with the minimum spanning
// tree of the component graph, an inter-component distance being that of
// the closest pair of points: Boruvka rounds (every component's shortest
// outgoing edge; the count at least halves) while there are many, then one
// scan filling a component x component table of closest pairs, and Kruskal
// on it. Appends the edges and returns how many.
int joinComponents(const Eigen::MatrixXf& x, const Eigen::VectorXf& norms, const RowMatrixXf& xr, int threads,
                   UnionFind& sets, int count, std::vector<Edge>& edges) {
  constexpr int kTableComponents = 1024;  // 12 MB of table per thread
  const int n = static_cast<int>(x.rows());
  int added = 0;
  auto join = [&](int i, int j) {
    if (!sets.unite(i, j)) return;  // already joined this round
    edges.push_back({std::min(i, j), std::max(i, j), edgeLength(xr, i, j)});
    ++added;
    --count;
  };
  std::vector<int> label(static_cast<size_t>(n));
  while (count > kTableComponents) {
    const int before = count;
    for (int i = 0; i < n; ++i) label[static_cast<size_t>(i)] = sets.find(i);
    std::vector<std::pair<float, int>> nearest(static_cast<size_t>(n));
    scanDistances(x, norms, threads, [&](Eigen::Index i, const float* d2, int) {
      std::pair<float, int> best{kInf, -1};
      const int own = label[static_cast<size_t>(i)];
      for (int j = 0; j < n; ++j)
        if (label[static_cast<size_t>(j)] != own && d2[j] < best.first) best = {d2[j], j};
      nearest[static_cast<size_t>(i)] = best;
    });
    std::vector<std::pair<float, int>> best(static_cast<size_t>(n), {kInf, -1});  // per root: (d2, point)
    for (int i = 0; i < n; ++i) {
      auto& b = best[static_cast<size_t>(label[static_cast<size_t>(i)])];
      if (nearest[static_cast<size_t>(i)].first < b.first) b = {nearest[static_cast<size_t>(i)].first, i};
    }
    for (int root = 0; root < n; ++root)
      if (const int i = best[static_cast<size_t>(root)].second; i >= 0) join(i, nearest[static_cast<size_t>(i)].second);
    NAVBENCH_ASSERT(count < before);
  }
  if (count <= 1) return added;

  // Compact component ids, then per thread the closest pair of every ordered
  // component pair (a = the row point's component).
  std::vector<int> id(static_cast<size_t>(n), -1);
  const size_t c = static_cast<size_t>(count);
  int next = 0;
  for (int i = 0; i < n; ++i) {
    int& root = id[static_cast<size_t>(sets.find(i))];
    if (root < 0) root = next++;
    label[static_cast<size_t>(i)] = root;
  }
  struct Pair {
    float d2 = kInf;
    int i = -1, j = -1;
    bool operator<(const Pair& o) const { return std::tie(d2, i, j) < std::tie(o.d2, o.i, o.j); }
  };
  // Points sorted by component (stably: original order within one), so each
  // row's distances to a component are one contiguous run.
  std::vector<int> order(static_cast<size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return label[static_cast<size_t>(a)] < label[static_cast<size_t>(b)]; });
  std::vector<int> start(c + 1, 0);
  for (int i = 0; i < n; ++i) ++start[static_cast<size_t>(label[static_cast<size_t>(i)]) + 1];
  for (size_t b = 0; b < c; ++b) start[b + 1] += start[b];
  Eigen::MatrixXf xp(n, x.cols());
  Eigen::VectorXf normsp(n);
  for (int r = 0; r < n; ++r) xp.row(r) = x.row(order[static_cast<size_t>(r)]), normsp[r] = norms[order[static_cast<size_t>(r)]];
  std::vector<std::vector<Pair>> tables(static_cast<size_t>(threads), std::vector<Pair>(c * c));
  scanDistances(xp, normsp, threads, [&](Eigen::Index r, const float* d2, int worker) {
    const int i = order[static_cast<size_t>(r)];
    const size_t a = static_cast<size_t>(label[static_cast<size_t>(i)]);
    Pair* row = tables[static_cast<size_t>(worker)].data() + a * c;
    for (size_t b = 0; b < c; ++b) {
      if (b == a) continue;
      const float* first = d2 + start[b];
      const Eigen::Index length = start[b + 1] - start[b];
      // A vectorised minimum; the scalar search for its place only when it
      // improves the table, which soon becomes rare.
      const float best = Eigen::Map<const Eigen::VectorXf>(first, length).minCoeff();
      if (best < row[b].d2) {
        const float* at = std::find(first, first + length, best);  // the first: lowest original index
        row[b] = {best, i, order[static_cast<size_t>(at - d2)]};
      }
    }
  });
  // Candidates a < b, the lexicographic minimum over threads and both
  // directions (so the choice does not depend on the thread count).
  std::vector<Pair> candidates;
  for (size_t a = 0; a < c; ++a)
    for (size_t b = a + 1; b < c; ++b) {
      Pair best;
      for (const auto& table : tables) {
        Pair ab = table[a * c + b], ba = table[b * c + a];
        std::swap(ba.i, ba.j);  // as the (a-side, b-side) pair
        if (ab.i >= 0 && ab < best) best = ab;
        if (ba.i >= 0 && ba < best) best = ba;
      }
      if (best.i >= 0) candidates.push_back(best);
    }
  std::sort(candidates.begin(), candidates.end());
  for (const Pair& p : candidates) {
    if (count == 1) break;
    join(p.i, p.j);
  }
  NAVBENCH_ASSERT(count == 1);
  return added;
}

void validate(const Eigen::MatrixXf& features, const LandmarkIsomapConfig& c) {
  const Eigen::Index n = features.rows();
  if (n < 2) fail("LandmarkIsomap: features has {} rows, need at least 2 points", n);
  if (features.cols() < 1) fail("LandmarkIsomap: features has no columns");
  if (!features.allFinite()) fail("LandmarkIsomap: features has non-finite values");
  if (c.neighbours < 1 || c.neighbours > n - 1)
    fail("LandmarkIsomap: neighbours = {} is outside [1, N - 1 = {}]", c.neighbours, n - 1);
  if (c.landmarks < 2) fail("LandmarkIsomap: landmarks = {} must be at least 2", c.landmarks);
  if (c.dimensions < 1 || c.dimensions >= std::min<Eigen::Index>(c.landmarks, n))
    fail("LandmarkIsomap: dimensions = {} is outside [1, min(landmarks, N) - 1 = {}]", c.dimensions,
         std::min<Eigen::Index>(c.landmarks, n) - 1);
  if (c.threads < 0) fail("LandmarkIsomap: threads = {} must be >= 0 (0 = one per hardware thread)", c.threads);
}

}  // namespace

Eigen::VectorXf LandmarkIsomap::place(const Eigen::VectorXd& sq_distances) const {
  if (sq_distances.size() != mean_sq_distance.size())
    fail("LandmarkIsomap::place: {} squared distances given, the fit has {} landmarks", sq_distances.size(),
         mean_sq_distance.size());
  const Eigen::VectorXd raw = -0.5 * pseudo_inverse * (sq_distances - mean_sq_distance);
  return ((raw - mean.transpose()).cwiseQuotient(scale.transpose())).cast<float>();
}

LandmarkIsomap fitLandmarkIsomap(const Eigen::MatrixXf& features, const LandmarkIsomapConfig& config) {
  validate(features, config);
  const int n = static_cast<int>(features.rows());
  const int k = config.neighbours;
  const int d = config.dimensions;
  const int threads = config.threads > 0 ? config.threads : hardwareThreads();
  LandmarkIsomap fit;

  // 1. kNN: the k nearest by the block products (ties: lower index), then
  // exact lengths from the difference vectors (the product form loses digits
  // for near-duplicates).
  auto t = Clock::now();
  const Eigen::VectorXf norms = features.rowwise().squaredNorm();
  const RowMatrixXf xr = features;
  std::vector<int> knn(static_cast<size_t>(n) * static_cast<size_t>(k));
  std::vector<std::vector<std::pair<float, int>>> heaps(static_cast<size_t>(threads));
  scanDistances(features, norms, threads, [&](Eigen::Index i, const float* d2, int worker) {
    auto& heap = heaps[static_cast<size_t>(worker)];  // max-heap of the k best so far
    heap.clear();
    for (int j = 0; j < n; ++j) {
      if (j == i) continue;
      const std::pair<float, int> candidate{d2[j], j};
      if (static_cast<int>(heap.size()) < k) {
        heap.push_back(candidate);
        std::push_heap(heap.begin(), heap.end());
      } else if (candidate < heap.front()) {
        std::pop_heap(heap.begin(), heap.end());
        heap.back() = candidate;
        std::push_heap(heap.begin(), heap.end());
      }
    }
    for (int r = 0; r < k; ++r) knn[static_cast<size_t>(i) * static_cast<size_t>(k) + static_cast<size_t>(r)] = heap[static_cast<size_t>(r)].second;
  });
  std::vector<Edge> edges;
  edges.reserve(knn.size());
  for (int i = 0; i < n; ++i)
    for (int r = 0; r < k; ++r) {
      const int j = knn[static_cast<size_t>(i) * static_cast<size_t>(k) + static_cast<size_t>(r)];
      edges.push_back({std::min(i, j), std::max(i, j), edgeLength(xr, i, j)});
    }
  fit.seconds.knn = since(t);

  // 2. Join components.
  t = Clock::now();
  UnionFind sets(n);
  int count = n;
  for (const Edge& e : edges) count -= sets.unite(e.u, e.v) ? 1 : 0;
  fit.components = count;
  fit.joining_edges = joinComponents(features, norms, xr, threads, sets, count, edges);
  const Graph graph = buildGraph(n, edges);
  fit.graph_edges = edges.size();
  fit.seconds.joining = since(t);

  // 3. Farthest-point landmarks in the graph metric, one Dijkstra each.
  t = Clock::now();
  const int m_max = std::min(config.landmarks, n);
  Eigen::MatrixXf dist(n, m_max);  // column l: geodesic distances from landmark l
  Eigen::VectorXf min_dist = Eigen::VectorXf::Constant(n, kInf);
  std::vector<uint64_t> heap;
  SeededRng rng(config.seed);
  int next = rng.range(0, n - 1);
  for (int l = 0; l < m_max; ++l) {
    if (l > 0) {
      Eigen::Index far = 0;
      // maxCoeff returns the first maximum: ties go to the lower index.
      if (min_dist.maxCoeff(&far) <= 0.0f) break;  // every point coincides with a landmark
      next = static_cast<int>(far);
    }
    fit.landmarks.push_back(next);
    dijkstra(graph, next, dist.col(l).data(), heap);
    min_dist = min_dist.cwiseMin(dist.col(l));
  }
  const int m = static_cast<int>(fit.landmarks.size());
  if (d >= m)
    fail("LandmarkIsomap: only {} distinct landmarks (points coincide), too few for dimensions = {}", m, d);
  fit.seconds.landmarks = since(t);

  // 4. Classical MDS on the landmarks.
  t = Clock::now();
  Eigen::MatrixXd delta(m, m);
  for (int a = 0; a < m; ++a)
    for (int b = 0; b < m; ++b) {
      const double g = dist(fit.landmarks[static_cast<size_t>(a)], b);
      delta(a, b) = g * g;
    }
  delta = 0.5 * (delta + delta.transpose()).eval();  // Dijkstra sums in different orders
  fit.mean_sq_distance = delta.rowwise().mean();
  const double total = fit.mean_sq_distance.mean();
  Eigen::MatrixXd b = -0.5 * ((delta.colwise() - fit.mean_sq_distance).rowwise() - fit.mean_sq_distance.transpose());
  b.array() -= 0.5 * total;
  const Eigenpairs eig = largestEigenpairs(b, d, config.seed);
  fit.eigenvalues = eig.values;
  if (!(eig.values[0] > 0.0)) fail("LandmarkIsomap: the landmarks' distances have no positive eigenvalue (all points coincide?)");
  fit.pseudo_inverse = Eigen::MatrixXd::Zero(d, m);
  for (int c = 0; c < d; ++c)
    // Dimensions without positive spread (a curve asked for 2-D) stay zero.
    if (eig.values[c] > 1e-9 * eig.values[0])
      fit.pseudo_inverse.row(c) = eig.vectors.col(c).transpose() / std::sqrt(eig.values[c]);
  fit.seconds.mds = since(t);

  // 5. Triangulation of every point, in row blocks.
  t = Clock::now();
  Eigen::MatrixXd raw(n, d);
  const Eigen::RowVectorXd offset = (fit.pseudo_inverse * fit.mean_sq_distance).transpose();
  constexpr Eigen::Index kRows = 1024;
  parallelFor(static_cast<size_t>((n + kRows - 1) / kRows), threads, [&](size_t blk) {
    const Eigen::Index r0 = static_cast<Eigen::Index>(blk) * kRows, rows = std::min<Eigen::Index>(kRows, n - r0);
    const Eigen::MatrixXd sq = dist.block(r0, 0, rows, m).cast<double>().array().square().matrix();
    raw.middleRows(r0, rows) = -0.5 * ((sq * fit.pseudo_inverse.transpose()).rowwise() - offset);
  });

  // 6. Standardise.
  fit.mean = raw.colwise().mean();
  raw.rowwise() -= fit.mean;
  fit.scale = (raw.array().square().colwise().mean()).sqrt().matrix();
  for (int c = 0; c < d; ++c)
    if (!(fit.scale[c] > 0.0)) fit.scale[c] = 1.0;
  fit.embedding = (raw.array().rowwise() / fit.scale.array()).matrix().cast<float>();
  fit.seconds.placement = since(t);
  return fit;
}

}  // namespace navbench::feudalnav
