#pragma once
// The few largest (algebraically) eigenpairs of a dense symmetric matrix, for
// classical MDS on ~2,000 landmarks: a full decomposition of a 2,000 x 2,000
// matrix takes ~18 s on one core here, Lanczos ~0.1 s.
#include <Eigen/Core>

#include <cstdint>

namespace navbench::feudalnav {

/// Eigenpairs in descending order of eigenvalue.
struct Eigenpairs {
  Eigen::VectorXd values;   ///< count largest eigenvalues, largest first (may be negative)
  Eigen::MatrixXd vectors;  ///< n x count, unit columns; each column's entry of largest magnitude is positive
};

/// The `count` algebraically largest eigenpairs of the symmetric matrix `a`
/// (only its lower triangle is read): Lanczos with full reorthogonalisation
/// from a seeded start vector, stopped when every wanted Ritz pair's residual
/// is below 1e-10 of the spectral radius estimate; small matrices, and runs
/// that do not converge within 400 steps, fall back to a dense solver.
/// Throws navbench::Error when `a` is not square or not finite, or count is
/// outside [1, n].
Eigenpairs largestEigenpairs(const Eigen::MatrixXd& a, int count, uint64_t seed = 0);

}  // namespace navbench::feudalnav
