#pragma once
/// @file
/// Preconditioned conjugate gradients for the Newton system, and the block-Jacobi
/// preconditioner. CG is used two ways: with the last Cholesky factorization as preconditioner
/// (factorization reuse: a few iterations instead of a new factorization) and as the iterative
/// solver for meshes too large to factor.

#include <functional>

#include <sinew/optimization/objective.hpp>

namespace sinew::optimization {

struct CgResult {
    bool converged = false;
    bool negative_curvature = false;  ///< pᵀAp ≤ 0 met: A is not positive definite
    int iterations = 0;
    double relative_residual = 0;     ///< ‖b − Ax‖ / ‖b‖ at return
};

/// y = A x for a symmetric matrix with its upper triangle stored (parallel over columns of
/// blocks of rows is not safe for the transpose part, so this is a fused serial pass over the
/// stored entries: each entry is read once for both triangles).
void symmetric_multiply(const SparseMatrix& A_upper, const VecX& x, VecX& y);

/// Solves A x = b by preconditioned CG, starting from the given x.
/// @param A_upper  SPD matrix, upper triangle stored
/// @param preconditioner  z = M⁻¹ r for an SPD approximation M of A
/// @param relative_tolerance  stop when ‖b − A x‖ ≤ relative_tolerance · ‖b‖
/// @param max_iterations  cap (returns converged = false when reached)
CgResult preconditioned_cg(const SparseMatrix& A_upper, const VecX& b,
                           const std::function<void(const VecX& r, VecX& z)>& preconditioner, VecX& x,
                           double relative_tolerance, int max_iterations);

/// Inverses of the 3×3 diagonal blocks of A over consecutive triples of unknowns (a vertex's
/// three DOFs where none of its coordinates is fixed alone), applied blockwise; a last partial
/// triple gets the inverse of its smaller block. Any such block-diagonal part of an SPD matrix
/// is SPD, so it is a valid preconditioner whatever the alignment.
class BlockJacobi {
public:
    /// @param A_upper  upper triangle stored
    explicit BlockJacobi(const SparseMatrix& A_upper);
    void apply(const VecX& r, VecX& z) const;

private:
    std::vector<Mat3> m_inverse;  // one per block of 3 consecutive DOFs
    Eigen::Index m_size;
};

}  // namespace sinew::optimization
