#include "agents/feudalnav/TopEigenpairs.h"

#include "core/Error.h"
#include "core/SeededRng.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>

namespace navbench::feudalnav {
namespace {

constexpr int kDenseBelow = 64;    // below this size the dense solver is as fast
constexpr int kMaxLanczos = 400;   // Krylov basis cap before the dense fallback
constexpr double kTolerance = 1e-10;

// Deterministic signs: the entry of largest magnitude of each column positive.
void fixSigns(Eigen::MatrixXd& vectors) {
  for (Eigen::Index c = 0; c < vectors.cols(); ++c) {
    Eigen::Index at = 0;
    vectors.col(c).cwiseAbs().maxCoeff(&at);
    if (vectors(at, c) < 0.0) vectors.col(c) *= -1.0;
  }
}

Eigenpairs dense(const Eigen::MatrixXd& a, int count) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(a);  // ascending, lower triangle
  Eigenpairs out;
  out.values = solver.eigenvalues().tail(count).reverse();
  out.vectors = solver.eigenvectors().rightCols(count).rowwise().reverse();
  return out;
}

}  // namespace

Eigenpairs largestEigenpairs(const Eigen::MatrixXd& a, int count, uint64_t seed) {
  const Eigen::Index n = a.rows();
  if (a.cols() != n || n == 0) fail("largestEigenpairs: matrix is {}x{}, expected a non-empty square matrix", a.rows(), a.cols());
  if (count < 1 || count > n) fail("largestEigenpairs: count {} is outside [1, {}]", count, n);
  if (!a.allFinite()) fail("largestEigenpairs: matrix has non-finite entries");

  Eigenpairs out;
  if (n < kDenseBelow) {
    out = dense(a, count);
    fixSigns(out.vectors);
    return out;
  }
  const auto sym = a.selfadjointView<Eigen::Lower>();
  const int max_steps = static_cast<int>(std::min<Eigen::Index>(n, kMaxLanczos));
  Eigen::MatrixXd q(n, max_steps);
  Eigen::VectorXd alpha(max_steps), beta(max_steps);
  SeededRng rng(seed);
  Eigen::VectorXd w(n);
  for (Eigen::Index i = 0; i < n; ++i) w[i] = rng.unit() - 0.5;
  q.col(0) = w.normalized();

  bool converged = false;
  double scale = 0.0;  // spectral radius estimate: the largest |alpha| or beta so far
  for (int j = 0; j < max_steps; ++j) {
    w.noalias() = sym * q.col(j);
    alpha[j] = q.col(j).dot(w);
    // Full reorthogonalisation, twice ("twice is enough"): keeps the basis
    // orthogonal so no spurious copies of converged eigenvalues appear.
    for (int pass = 0; pass < 2; ++pass) {
      const auto basis = q.leftCols(j + 1);
      w.noalias() -= basis * (basis.transpose() * w);
    }
    beta[j] = w.norm();
    scale = std::max({scale, std::abs(alpha[j]), beta[j]});
    const int steps = j + 1;
    // Breakdown: the Krylov space is invariant and its Ritz pairs are exact.
    const bool breakdown = beta[j] <= 1e-12 * scale;
    if (steps >= count && (breakdown || steps % 5 == 0 || steps == max_steps)) {
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> ritz;
      ritz.computeFromTridiagonal(alpha.head(steps), beta.head(steps - 1));
      const Eigen::VectorXd& theta = ritz.eigenvalues();  // ascending
      const double radius = std::max(std::abs(theta[0]), std::abs(theta[steps - 1]));
      converged = true;
      for (int i = 0; i < count && converged && !breakdown; ++i) {
        // The residual of Ritz pair i is |beta_j| times its vector's last entry.
        const double residual = std::abs(beta[j] * ritz.eigenvectors()(steps - 1, steps - 1 - i));
        converged = residual <= kTolerance * radius;
      }
      if (converged) {
        out.values = theta.tail(count).reverse();
        out.vectors = q.leftCols(steps) * ritz.eigenvectors().rightCols(count).rowwise().reverse();
        for (Eigen::Index c = 0; c < out.vectors.cols(); ++c) out.vectors.col(c).normalize();
        break;
      }
    }
    // A breakdown before `count` pairs means repeated eigenvalues Lanczos
    // cannot separate: the dense solver answers.
    if (breakdown || steps == max_steps) break;
    q.col(j + 1) = w / beta[j];
  }
  if (!converged) out = dense(a, count);
  fixSigns(out.vectors);
  return out;
}

}  // namespace navbench::feudalnav
