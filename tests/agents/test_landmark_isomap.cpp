// Landmark Isomap and its eigen solver against geometry with known answers:
// curves and rolls whose arc length is known, Euclidean configurations where
// classical MDS is exact, hand-built spectra.
#include "agents/feudalnav/LandmarkIsomap.h"
#include "agents/feudalnav/TopEigenpairs.h"

#include "core/Error.h"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

namespace navbench::feudalnav {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Ranks (0-based, ties averaged).
Eigen::VectorXd ranks(const Eigen::VectorXd& v) {
  std::vector<int> order(static_cast<size_t>(v.size()));
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return v[a] < v[b]; });
  Eigen::VectorXd r(v.size());
  for (size_t i = 0; i < order.size();) {
    size_t j = i;
    while (j + 1 < order.size() && v[order[j + 1]] == v[order[i]]) ++j;
    for (size_t t = i; t <= j; ++t) r[order[t]] = 0.5 * static_cast<double>(i + j);
    i = j + 1;
  }
  return r;
}

double spearman(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  Eigen::VectorXd ra = ranks(a), rb = ranks(b);
  ra.array() -= ra.mean();
  rb.array() -= rb.mean();
  return ra.dot(rb) / (ra.norm() * rb.norm());
}

// A random orthonormal D x k basis (seeded).
Eigen::MatrixXd randomBasis(int dims, int k, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal;
  Eigen::MatrixXd g(dims, k);
  for (int i = 0; i < g.size(); ++i) g.data()[i] = normal(rng);
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(g);
  return qr.householderQ() * Eigen::MatrixXd::Identity(dims, k);
}

// An Archimedean spiral r = 1 + 0.5 theta over two turns (3.1 between
// turns), sampled every `step` of arc length; arc length returned in s.
Eigen::MatrixXd spiral(double step, Eigen::VectorXd& s) {
  std::vector<Eigen::Vector2d> pts;
  std::vector<double> arc;
  double theta = 0.0, length = 0.0;
  while (theta < 4.0 * kPi) {
    const double r = 1.0 + 0.5 * theta;
    pts.emplace_back(r * std::cos(theta), r * std::sin(theta));
    arc.push_back(length);
    const double speed = std::sqrt(r * r + 0.25);  // |d(point)/d(theta)|
    theta += step / speed;
    length += step;
  }
  Eigen::MatrixXd out(static_cast<Eigen::Index>(pts.size()), 2);
  s.resize(out.rows());
  for (Eigen::Index i = 0; i < out.rows(); ++i) out.row(i) = pts[static_cast<size_t>(i)].transpose(), s[i] = arc[static_cast<size_t>(i)];
  return out;
}

Eigen::VectorXd firstPrincipalComponent(const Eigen::MatrixXd& x) {
  const Eigen::MatrixXd c = x.rowwise() - x.colwise().mean();
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(c, Eigen::ComputeThinU);
  return svd.matrixU().col(0);
}

void expectStandardised(const Eigen::MatrixXf& y) {
  for (Eigen::Index c = 0; c < y.cols(); ++c) {
    const Eigen::ArrayXd col = y.col(c).cast<double>().array();
    EXPECT_NEAR(col.mean(), 0.0, 1e-5) << "column " << c;
    EXPECT_NEAR(std::sqrt((col - col.mean()).square().mean()), 1.0, 1e-5) << "column " << c;
  }
}

TEST(LargestEigenpairs, FindsTheAlgebraicallyLargestNotTheLargestMagnitude) {
  // A = Q diag(lambda) Q^T with the biggest magnitudes negative.
  const int n = 300;
  const Eigen::MatrixXd q = randomBasis(n, n, 7);
  Eigen::VectorXd lambda(n);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> small(-1.0, 1.0);
  for (int i = 0; i < n; ++i) lambda[i] = small(rng);
  lambda[10] = 50.0, lambda[20] = 40.0, lambda[30] = 3.0, lambda[40] = -200.0, lambda[50] = -100.0;
  const Eigen::MatrixXd a = q * lambda.asDiagonal() * q.transpose();
  const Eigenpairs e = largestEigenpairs(a, 3);
  ASSERT_EQ(e.values.size(), 3);
  EXPECT_NEAR(e.values[0], 50.0, 1e-8);
  EXPECT_NEAR(e.values[1], 40.0, 1e-8);
  EXPECT_NEAR(e.values[2], 3.0, 1e-8);
  EXPECT_NEAR(std::abs(e.vectors.col(0).dot(q.col(10))), 1.0, 1e-8);
  EXPECT_NEAR(std::abs(e.vectors.col(1).dot(q.col(20))), 1.0, 1e-8);
  EXPECT_NEAR(std::abs(e.vectors.col(2).dot(q.col(30))), 1.0, 1e-8);
  for (int c = 0; c < 3; ++c) {
    Eigen::Index at;
    e.vectors.col(c).cwiseAbs().maxCoeff(&at);
    EXPECT_GT(e.vectors(at, c), 0.0) << "sign convention, column " << c;
  }
}

TEST(LargestEigenpairs, LowRankMatrixEndsLanczosEarlyWithExactPairs) {
  const int n = 200;
  const Eigen::MatrixXd q = randomBasis(n, 2, 11);
  const Eigen::MatrixXd a = 5.0 * q.col(0) * q.col(0).transpose() + 2.0 * q.col(1) * q.col(1).transpose();
  const Eigenpairs e = largestEigenpairs(a, 3);
  EXPECT_NEAR(e.values[0], 5.0, 1e-10);
  EXPECT_NEAR(e.values[1], 2.0, 1e-10);
  EXPECT_NEAR(e.values[2], 0.0, 1e-10);
  EXPECT_NEAR(std::abs(e.vectors.col(1).dot(q.col(1))), 1.0, 1e-10);
}

TEST(LargestEigenpairs, RejectsBadInput) {
  EXPECT_THROW(largestEigenpairs(Eigen::MatrixXd::Zero(3, 4), 1), Error);
  EXPECT_THROW(largestEigenpairs(Eigen::MatrixXd::Identity(3, 3), 0), Error);
  EXPECT_THROW(largestEigenpairs(Eigen::MatrixXd::Identity(3, 3), 4), Error);
  Eigen::MatrixXd nan = Eigen::MatrixXd::Identity(3, 3);
  nan(1, 1) = std::nan("");
  EXPECT_THROW(largestEigenpairs(nan, 1), Error);
}

TEST(LandmarkIsomap, UnrollsASpiralIn10D) {
  Eigen::VectorXd s;
  const Eigen::MatrixXd plane = spiral(0.05, s);
  const Eigen::MatrixXd x = plane * randomBasis(10, 2, 1).transpose();
  LandmarkIsomapConfig c;
  c.neighbours = 8;
  c.landmarks = 100;
  const LandmarkIsomap fit = fitLandmarkIsomap(x.cast<float>(), c);
  ASSERT_EQ(fit.embedding.rows(), x.rows());
  ASSERT_EQ(fit.embedding.cols(), 2);
  EXPECT_EQ(fit.components, 1);
  EXPECT_EQ(fit.joining_edges, 0);
  EXPECT_EQ(fit.landmarks.size(), 100u);
  EXPECT_GT(std::abs(spearman(fit.embedding.col(0).cast<double>(), s)), 0.99);
  // The test can tell: a linear method does not unroll the spiral.
  EXPECT_LT(std::abs(spearman(firstPrincipalComponent(x), s)), 0.9);
}

TEST(LandmarkIsomap, UnrollsASwissRollIntoArcLengthAndHeight) {
  // The roll r = theta / 2 for theta in [1.5 pi, 4.5 pi] (layers 3.1 apart),
  // height [0, 6]; a jittered grid in (arc length, height).
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> jitter(-0.15, 0.15);
  std::vector<Eigen::Vector3d> pts;
  std::vector<double> arc, height;
  const double step = 0.35;
  double theta = 1.5 * kPi, length = 0.0;
  while (theta < 4.5 * kPi) {
    for (double h = 0.0; h <= 6.0; h += step) {
      const double th = theta + jitter(rng) * step / (0.5 * theta), hh = h + jitter(rng) * step;
      pts.emplace_back(0.5 * th * std::cos(th), hh, 0.5 * th * std::sin(th));
      arc.push_back(length), height.push_back(hh);
    }
    theta += step / std::sqrt(0.25 * theta * theta + 0.25);
    length += step;
  }
  Eigen::MatrixXf x(static_cast<Eigen::Index>(pts.size()), 3);
  for (Eigen::Index i = 0; i < x.rows(); ++i) x.row(i) = pts[static_cast<size_t>(i)].cast<float>().transpose();
  LandmarkIsomapConfig c;
  c.neighbours = 10;
  c.landmarks = 150;
  const LandmarkIsomap fit = fitLandmarkIsomap(x, c);
  EXPECT_EQ(fit.components, 1);
  const Eigen::Map<const Eigen::VectorXd> s(arc.data(), static_cast<Eigen::Index>(arc.size()));
  const Eigen::Map<const Eigen::VectorXd> h(height.data(), static_cast<Eigen::Index>(height.size()));
  EXPECT_GT(std::abs(spearman(fit.embedding.col(0).cast<double>(), s)), 0.99);
  EXPECT_GT(std::abs(spearman(fit.embedding.col(1).cast<double>(), h)), 0.95);
  expectStandardised(fit.embedding);
  EXPECT_GT(fit.eigenvalues[0], fit.eigenvalues[1]);
  EXPECT_GT(fit.eigenvalues[1], 0.0);
}

TEST(LandmarkIsomap, JoinsSeparateSegmentsAndEmbedsEveryPoint) {
  // Two parallel segments 5 apart, each 60 points 0.05 apart: the 3-NN graph
  // has two components.
  Eigen::MatrixXf x(120, 3);
  for (int i = 0; i < 60; ++i) {
    x.row(i) << 0.05f * static_cast<float>(i), 0.0f, 0.0f;
    x.row(60 + i) << 0.05f * static_cast<float>(i), 5.0f, 1.0f;
  }
  LandmarkIsomapConfig c;
  c.neighbours = 3;
  c.landmarks = 20;
  const LandmarkIsomap fit = fitLandmarkIsomap(x, c);
  EXPECT_EQ(fit.components, 2);
  EXPECT_EQ(fit.joining_edges, 1);
  EXPECT_TRUE(fit.embedding.allFinite());
  expectStandardised(fit.embedding);
  // Each segment is still laid out in order along the first axis.
  Eigen::VectorXd along(60);
  for (int i = 0; i < 60; ++i) along[i] = i;
  EXPECT_GT(std::abs(spearman(fit.embedding.col(0).head(60).cast<double>(), along)), 0.99);
  EXPECT_GT(std::abs(spearman(fit.embedding.col(0).tail(60).cast<double>(), along)), 0.99);
}

TEST(LandmarkIsomap, ManyComponentsAreJoinedByTheirShortestEdges) {
  // 1,100 pairs of points on a line, gaps 1-2 apart (unequal, so the tree is
  // unique), 1-NN: 1,100 components, more than one table holds, so Boruvka
  // rounds run first. The shortest joins link neighbouring pairs only, which
  // keeps geodesics equal to distances along the line: the 1-D embedding is
  // then exactly the (standardised) position.
  const int pairs = 1100;
  Eigen::MatrixXf x(2 * pairs, 2);
  Eigen::VectorXd position(2 * pairs);
  double at = 0.0;
  for (int p = 0; p < pairs; ++p) {
    for (int q = 0; q < 2; ++q) {
      position[2 * p + q] = at + 0.1 * q;
      x.row(2 * p + q) << static_cast<float>(position[2 * p + q]), 0.0f;
    }
    at += 1.0 + 0.001 * ((p * 37) % 1000);
  }
  LandmarkIsomapConfig c;
  c.neighbours = 1;
  c.landmarks = 40;
  c.dimensions = 1;
  const LandmarkIsomap fit = fitLandmarkIsomap(x, c);
  EXPECT_EQ(fit.components, pairs);
  EXPECT_EQ(fit.joining_edges, pairs - 1);
  ASSERT_TRUE(fit.embedding.allFinite());
  Eigen::VectorXd expected = position.array() - position.mean();
  expected /= std::sqrt(expected.array().square().mean());
  const Eigen::VectorXd got = fit.embedding.col(0).cast<double>();
  const double sign = got.dot(expected) > 0 ? 1.0 : -1.0;
  EXPECT_LT((sign * got - expected).cwiseAbs().maxCoeff(), 1e-3);
}

TEST(LandmarkIsomap, FewComponentsAreJoinedByTheirShortestEdges) {
  // The same with 30 pairs: the component table alone.
  const int pairs = 30;
  Eigen::MatrixXf x(2 * pairs, 2);
  Eigen::VectorXd position(2 * pairs);
  double at = 0.0;
  for (int p = 0; p < pairs; ++p) {
    for (int q = 0; q < 2; ++q) {
      position[2 * p + q] = at + 0.1 * q;
      x.row(2 * p + q) << static_cast<float>(position[2 * p + q]), 0.0f;
    }
    at += 1.0 + 0.01 * ((p * 7) % 30);
  }
  LandmarkIsomapConfig c;
  c.neighbours = 1;
  c.landmarks = 20;
  c.dimensions = 1;
  const LandmarkIsomap fit = fitLandmarkIsomap(x, c);
  EXPECT_EQ(fit.components, pairs);
  EXPECT_EQ(fit.joining_edges, pairs - 1);
  Eigen::VectorXd expected = position.array() - position.mean();
  expected /= std::sqrt(expected.array().square().mean());
  const Eigen::VectorXd got = fit.embedding.col(0).cast<double>();
  const double sign = got.dot(expected) > 0 ? 1.0 : -1.0;
  EXPECT_LT((sign * got - expected).cwiseAbs().maxCoeff(), 1e-3);
}

TEST(LandmarkIsomap, StraightLineWithAllPointsAsLandmarksIsTheStandardisedArcLength) {
  // On a line the graph geodesic is the Euclidean distance and 1-D classical
  // MDS gives the centred positions: standardised, (t - mean t) / std t up to sign.
  const int n = 40;
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(0.0, 10.0);
  Eigen::VectorXd t(n);
  for (int i = 0; i < n; ++i) t[i] = u(rng);
  const Eigen::VectorXd dir = randomBasis(5, 1, 4).col(0);
  const Eigen::MatrixXd x = t * dir.transpose();
  LandmarkIsomapConfig c;
  c.neighbours = 4;
  c.landmarks = n;
  c.dimensions = 1;
  const LandmarkIsomap fit = fitLandmarkIsomap(x.cast<float>(), c);
  EXPECT_EQ(fit.landmarks.size(), static_cast<size_t>(n));
  Eigen::VectorXd expected = t.array() - t.mean();
  expected /= std::sqrt(expected.array().square().mean());
  const Eigen::VectorXd got = fit.embedding.col(0).cast<double>();
  const double sign = got.dot(expected) > 0 ? 1.0 : -1.0;
  EXPECT_LT((sign * got - expected).cwiseAbs().maxCoeff(), 1e-4);
}

// Points in a plane of 10-D with the complete graph (k = N - 1): geodesics are
// Euclidean distances, so classical MDS recovers the configuration exactly.
struct Planar {
  Eigen::MatrixXd plane, x;
};
Planar planar(int n) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Planar p;
  p.plane.resize(n, 2);
  for (int i = 0; i < n; ++i) p.plane.row(i) << 3.0 * u(rng), u(rng);  // distinct spreads: distinct axes
  p.x = p.plane * randomBasis(10, 2, 8).transpose();
  return p;
}

TEST(LandmarkIsomap, AllLandmarksAgreesWithPca) {
  // Classical MDS on Euclidean distances is PCA; here PCA by the SVD of the
  // centred points, a different route from the eigenvectors of B.
  const Planar p = planar(120);
  LandmarkIsomapConfig c;
  c.neighbours = 119;
  c.landmarks = 120;
  const LandmarkIsomap fit = fitLandmarkIsomap(p.x.cast<float>(), c);
  const Eigen::MatrixXd centred = p.x.rowwise() - p.x.colwise().mean();
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(centred, Eigen::ComputeThinU);
  for (int k = 0; k < 2; ++k) {
    Eigen::VectorXd expected = svd.matrixU().col(k);
    expected /= std::sqrt(expected.array().square().mean());
    const Eigen::VectorXd got = fit.embedding.col(k).cast<double>();
    const double sign = got.dot(expected) > 0 ? 1.0 : -1.0;
    EXPECT_LT((sign * got - expected).cwiseAbs().maxCoeff(), 1e-3) << "axis " << k;
  }
}

TEST(LandmarkIsomap, FewLandmarksTriangulateEveryPointExactly) {
  // 20 landmarks of 200 points: the raw (unstandardised) embedding still
  // reproduces every pairwise distance, and place() reproduces the rows.
  const Planar p = planar(200);
  LandmarkIsomapConfig c;
  c.neighbours = 199;
  c.landmarks = 20;
  const LandmarkIsomap fit = fitLandmarkIsomap(p.x.cast<float>(), c);
  ASSERT_EQ(fit.landmarks.size(), 20u);
  const Eigen::MatrixXd raw =
      (fit.embedding.cast<double>().array().rowwise() * fit.scale.array()).rowwise() + fit.mean.array();
  double worst = 0.0;
  for (int i = 0; i < 200; ++i)
    for (int j = i + 1; j < 200; ++j)
      worst = std::max(worst, std::abs((raw.row(i) - raw.row(j)).norm() - (p.plane.row(i) - p.plane.row(j)).norm()));
  EXPECT_LT(worst, 1e-3);
  for (int i : {0, 57, 199}) {
    Eigen::VectorXd sq(20);
    for (int l = 0; l < 20; ++l) sq[l] = (p.x.row(i) - p.x.row(fit.landmarks[static_cast<size_t>(l)])).squaredNorm();
    EXPECT_LT((fit.place(sq) - fit.embedding.row(i).transpose()).cwiseAbs().maxCoeff(), 1e-3) << "point " << i;
  }
  EXPECT_THROW(fit.place(Eigen::VectorXd::Zero(19)), Error);
}

TEST(LandmarkIsomap, SameResultForAnyThreadCount) {
  Eigen::VectorXd s;
  const Eigen::MatrixXf x = (spiral(0.1, s) * randomBasis(6, 2, 3).transpose()).cast<float>();
  LandmarkIsomapConfig c;
  c.landmarks = 50;
  c.seed = 4;
  c.threads = 1;
  const LandmarkIsomap one = fitLandmarkIsomap(x, c);
  c.threads = 2;
  const LandmarkIsomap two = fitLandmarkIsomap(x, c);
  EXPECT_EQ(one.landmarks, two.landmarks);
  EXPECT_EQ(one.embedding, two.embedding);
}

TEST(LandmarkIsomap, RejectsBadInputNamingTheField) {
  const Eigen::MatrixXf x = Eigen::MatrixXf::Random(20, 3);
  auto message = [&](LandmarkIsomapConfig c, const Eigen::MatrixXf& f) {
    try {
      fitLandmarkIsomap(f, c);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  LandmarkIsomapConfig c;
  c.neighbours = 20;
  EXPECT_NE(message(c, x).find("neighbours = 20"), std::string::npos);
  c = {};
  c.dimensions = 0;
  EXPECT_NE(message(c, x).find("dimensions = 0"), std::string::npos);
  c = {};
  c.landmarks = 5;
  c.dimensions = 5;
  EXPECT_NE(message(c, x).find("dimensions = 5"), std::string::npos);
  Eigen::MatrixXf bad = x;
  bad(3, 1) = std::nanf("");
  EXPECT_NE(message({}, bad).find("non-finite"), std::string::npos);
  EXPECT_NE(message({}, Eigen::MatrixXf::Zero(1, 3)).find("at least 2"), std::string::npos);
  // All points in one place: one distinct landmark, no 1-D embedding.
  c = {};
  c.neighbours = 3;
  c.dimensions = 1;
  EXPECT_NE(message(c, Eigen::MatrixXf::Ones(10, 3)).find("distinct landmarks"), std::string::npos);
}

}  // namespace
}  // namespace navbench::feudalnav
