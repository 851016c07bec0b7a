#include <sinew/distributed/distributed_hessian.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

#include <sinew/common/error.hpp>
#include <sinew/common/log.hpp>
#include <sinew/distributed/petsc_support.hpp>

namespace sinew::distributed {

using detail::check;
using detail::seconds_since;
using Clock = std::chrono::steady_clock;

namespace {

/// Adds the upper-triangular CSC matrix `share` (the pattern's free numbering) and its mirror
/// below the diagonal into A (distributed numbering G), a column and its mirrored row at a time.
PetscErrorCode add_both_triangles(Mat A, const optimization::SparseMatrix& share, const std::vector<int>& G)
{
    std::vector<PetscInt> rows;
    std::vector<PetscScalar> values;
    for (Eigen::Index j = 0; j < share.outerSize(); ++j) {
        const int begin = share.outerIndexPtr()[j];
        const int end = share.outerIndexPtr()[j + 1];
        if (begin == end) continue;
        const PetscInt gj = G[static_cast<std::size_t>(j)];
        rows.clear();
        values.clear();
        for (int p = begin; p < end; ++p) {
            rows.push_back(G[static_cast<std::size_t>(share.innerIndexPtr()[p])]);
            values.push_back(share.valuePtr()[p]);
        }
        // Column j's upper entries (i ≤ j), then the same entries as row j without the
        // diagonal, which is stored last when present.
        PetscErrorCode error =
            MatSetValues(A, static_cast<PetscInt>(rows.size()), rows.data(), 1, &gj, values.data(), ADD_VALUES);
        if (error != 0) return error;
        PetscInt n_lower = static_cast<PetscInt>(rows.size());
        if (share.innerIndexPtr()[end - 1] == j) --n_lower;
        if (n_lower > 0 && (error = MatSetValues(A, 1, &gj, n_lower, rows.data(), values.data(), ADD_VALUES)) != 0)
            return error;
    }
    return 0;
}

}  // namespace

DistributedHessian::DistributedHessian(const Session& session, const fem::HessianPattern& pattern,
                                       const RankNumbering& numbering, const VecX* rest_positions,
                                       bool reuse_preconditioner, MatrixRole role)
    : m_session(session), m_numbering(numbering), m_reuse(reuse_preconditioner), m_role(role)
{
    m_begin = numbering.begin;
    m_end = numbering.end;
    const PetscInt n_local = m_end - m_begin;
    const PetscInt n = numbering.size;
    const fem::DofMap& dofs = pattern.dofs();
    if (static_cast<int>(numbering.global_of_free.size()) != dofs.num_free() ||
        static_cast<PetscInt>(numbering.free_of_owned.size()) != n_local)
        fail("DistributedHessian: the rank's numbering has {} free DOFs, its pattern {}",
             numbering.global_of_free.size(), dofs.num_free());

    // Vertices entirely free or entirely fixed: the free DOFs come in whole vertex triplets
    // (the distributed numbering keeps a vertex's DOFs together), so the matrix gets block
    // size 3 and GAMG the rigid-body modes as its near null space, which it needs to coarsen
    // elasticity well.
    const bool whole_vertices = numbering.whole_vertices;
    // The full DOF of each owned row: its axis (the translations) and its rest position.
    std::vector<int> dof_of_owned(static_cast<std::size_t>(n_local));
    for (std::size_t row = 0; row < dof_of_owned.size(); ++row)
        dof_of_owned[row] = dofs.full_index(numbering.free_of_owned[row]);
    m_component_of_owned.resize(dof_of_owned.size());
    for (std::size_t row = 0; row < dof_of_owned.size(); ++row)
        m_component_of_owned[row] = static_cast<char>(dof_of_owned[row] % 3);
    // Preallocation from the shares: each rank lays its share's structure into a
    // MATPREALLOCATOR, whose assembly sends the rows owned elsewhere to their owners; the owner
    // then knows every column of its rows (the union over the ranks touching them), and H gets
    // exactly that structure, zeros in place. No rank holds the whole body's pattern.
    Mat preallocator = nullptr;
    check(MatCreate(PETSC_COMM_WORLD, &preallocator), "MatCreate");
    check(MatSetSizes(preallocator, n_local, n_local, n, n), "MatSetSizes");
    check(MatSetType(preallocator, MATPREALLOCATOR), "MatSetType");
    if (whole_vertices) check(MatSetBlockSize(preallocator, 3), "MatSetBlockSize");
    check(MatSetUp(preallocator), "MatSetUp");
    check(add_both_triangles(preallocator, pattern.make_matrix(), numbering.global_of_free), "MatSetValues");
    check(MatAssemblyBegin(preallocator, MAT_FINAL_ASSEMBLY), "MatAssemblyBegin");
    check(MatAssemblyEnd(preallocator, MAT_FINAL_ASSEMBLY), "MatAssemblyEnd");
    check(MatCreate(PETSC_COMM_WORLD, &m_H), "MatCreate");
    check(MatSetSizes(m_H, n_local, n_local, n, n), "MatSetSizes");
    check(MatSetType(m_H, MATAIJ), "MatSetType");
    if (whole_vertices) check(MatSetBlockSize(m_H, 3), "MatSetBlockSize");
    check(MatPreallocatorPreallocate(preallocator, PETSC_TRUE, m_H), "MatPreallocatorPreallocate");
    MatDestroy(&preallocator);
    check(MatSetOption(m_H, MAT_NEW_NONZERO_ALLOCATION_ERR, PETSC_TRUE), "MatSetOption");

    check(MatCreateVecs(m_H, &m_x, &m_b), "MatCreateVecs");
    if (whole_vertices && rest_positions != nullptr) {
        Vec coordinates = nullptr;
        check(VecDuplicate(m_x, &coordinates), "VecDuplicate");
        PetscScalar* c = nullptr;
        check(VecGetArray(coordinates, &c), "VecGetArray");
        for (PetscInt g = m_begin; g < m_end; ++g)
            c[g - m_begin] = (*rest_positions)[dof_of_owned[static_cast<std::size_t>(g - m_begin)]];
        check(VecRestoreArray(coordinates, &c), "VecRestoreArray");
        MatNullSpace rigid = nullptr;
        check(MatNullSpaceCreateRigidBody(coordinates, &rigid), "MatNullSpaceCreateRigidBody");
        check(MatSetNearNullSpace(m_H, rigid), "MatSetNearNullSpace");
        MatNullSpaceDestroy(&rigid);
        VecDestroy(&coordinates);
    }
    // A direction reaches the rank's free DOFs alone: its element vertices'.
    const std::vector<PetscInt> local_global(numbering.global_of_free.begin(), numbering.global_of_free.end());
    for (PetscInt g : local_global) m_local_ghosts += g < m_begin || g >= m_end;
    check(VecCreateSeq(PETSC_COMM_SELF, static_cast<PetscInt>(local_global.size()), &m_x_local), "VecCreateSeq");
    IS local_indices = nullptr;
    check(ISCreateGeneral(PETSC_COMM_SELF, static_cast<PetscInt>(local_global.size()), local_global.data(),
                          PETSC_COPY_VALUES, &local_indices),
          "ISCreateGeneral");
    check(VecScatterCreate(m_x, local_indices, m_x_local, nullptr, &m_to_local), "VecScatterCreate");
    ISDestroy(&local_indices);

    check(KSPCreate(PETSC_COMM_WORLD, &m_ksp), "KSPCreate");
    check(KSPSetType(m_ksp, KSPCG), "KSPSetType");
    PC pc = nullptr;
    check(KSPGetPC(m_ksp, &pc), "KSPGetPC");
    check(PCSetType(pc, PCGAMG), "PCSetType");
    // The Chebyshev smoothers' eigenvalue bounds from their own Krylov estimate, not from the
    // smoothed-aggregation step's: with the barrier's stiff vertex blocks (a body hitting the
    // ground) the latter underestimated and the preconditioner became indefinite (CG stopped
    // with DIVERGED_INDEFINITE_PC on example 05's first contact).
    check(PCGAMGSetUseSAEstEig(pc, PETSC_FALSE), "PCGAMGSetUseSAEstEig");
    check(KSPSetNormType(m_ksp, KSP_NORM_UNPRECONDITIONED), "KSPSetNormType");
    check(KSPSetTolerances(m_ksp, DEFAULT_KSP_RTOL, 1e-300, PETSC_DEFAULT, DEFAULT_KSP_MAX_ITERATIONS),
          "KSPSetTolerances");
    // -ksp_type, -pc_type, -ksp_rtol, ... from the scene, the command line and PETSC_OPTIONS.
    check(KSPSetFromOptions(m_ksp), "KSPSetFromOptions (an unknown PETSc option value?)");
}

DistributedHessian::~DistributedHessian()
{
    KSPDestroy(&m_ksp);
    for (Vec& t : m_translations) VecDestroy(&t);
    VecDestroy(&m_work);
    VecScatterDestroy(&m_to_local);
    VecDestroy(&m_x_local);
    VecDestroy(&m_x);
    VecDestroy(&m_b);
    MatDestroy(&m_H);
}

void DistributedHessian::prepare(const optimization::SparseMatrix& share)
{
    const auto start = Clock::now();
    check(MatZeroEntries(m_H), "MatZeroEntries of the Newton matrix");
    m_statistics.setup_seconds += seconds_since(start);
    // Every rank's share, the entries of rows owned elsewhere travelling at assembly.
    const auto assembly_start = Clock::now();
    check(add_both_triangles(m_H, share, m_numbering.global_of_free), "MatSetValues of the rank's share");
    check(MatAssemblyBegin(m_H, MAT_FINAL_ASSEMBLY), "MatAssemblyBegin of the Newton matrix");
    check(MatAssemblyEnd(m_H, MAT_FINAL_ASSEMBLY), "MatAssemblyEnd of the Newton matrix");
    m_statistics.element_assembly_seconds += seconds_since(assembly_start);
    const auto setup_start = Clock::now();
    MatSetOption(m_H, MAT_SYMMETRIC, PETSC_TRUE);
    MatSetOption(m_H, MAT_SPD, PETSC_TRUE);
    check(KSPSetOperators(m_ksp, m_H, m_H), "KSPSetOperators");
    // Without reuse, KSP's own setting stands (-ksp_reuse_preconditioner keeps the first one).
    if (m_reuse) {
        m_kept = m_fresh_iterations > 0 &&
                 static_cast<double>(m_last_iterations) <= REUSE_GROWTH * static_cast<double>(m_fresh_iterations);
        check(KSPSetReusePreconditioner(m_ksp, m_kept ? PETSC_TRUE : PETSC_FALSE), "KSPSetReusePreconditioner");
    }
    if (m_work != nullptr) find_free_translations();
    m_statistics.setup_seconds += seconds_since(setup_start);
}

void DistributedHessian::remove_free_translations()
{
    if (m_work != nullptr) return;
    check(VecDuplicate(m_x, &m_work), "VecDuplicate");
    for (int axis = 0; axis < 3; ++axis) {
        Vec& t = m_translations[static_cast<std::size_t>(axis)];
        check(VecDuplicate(m_x, &t), "VecDuplicate");
        PetscScalar* entries = nullptr;
        check(VecGetArray(t, &entries), "VecGetArray");
        for (PetscInt g = m_begin; g < m_end; ++g)
            entries[g - m_begin] = m_component_of_owned[static_cast<std::size_t>(g - m_begin)] == axis ? 1.0 : 0.0;
        check(VecRestoreArray(t, &entries), "VecRestoreArray");
        PetscReal norm = 0;
        check(VecNormalize(t, &norm), "VecNormalize");
        if (norm == 0) VecDestroy(&t);  // no free DOF along this axis
    }
}

void DistributedHessian::find_free_translations()
{
    // Relative to the matrix's scale: an axis that anything holds (a fixed vertex, contact,
    // a spring) gives tᵀHt of the order of that stiffness over #DOFs, far above round-off.
    constexpr double RELATIVE_TOLERANCE = 1e-10;
    const double scale = mean_abs_diagonal();
    m_free_translations.clear();
    for (int axis = 0; axis < 3; ++axis) {
        const Vec t = m_translations[static_cast<std::size_t>(axis)];
        if (t == nullptr) continue;
        check(MatMult(m_H, t, m_work), "MatMult of the Newton matrix");
        PetscScalar curvature = 0;
        check(VecDot(t, m_work, &curvature), "VecDot");
        if (std::abs(curvature) <= RELATIVE_TOLERANCE * scale) m_free_translations.push_back(axis);
    }
}

void DistributedHessian::take_free_translations_out_of_x()
{
    if (m_free_translations.empty()) return;
    constexpr double RELATIVE_TOLERANCE = 1e-8;  // of b's part along t, against ‖b‖
    PetscReal b_norm = 0;
    check(VecNorm(m_b, NORM_2, &b_norm), "VecNorm");
    bool removed = false;
    for (int axis : m_free_translations) {
        const Vec t = m_translations[static_cast<std::size_t>(axis)];
        PetscScalar along_b = 0, along_x = 0;
        check(VecDot(t, m_b, &along_b), "VecDot");
        // A load along a free axis has no equilibrium: its direction is the serial run's too.
        if (std::abs(along_b) > RELATIVE_TOLERANCE * b_norm) continue;
        check(VecDot(t, m_x, &along_x), "VecDot");
        check(VecAXPY(m_x, -along_x, t), "VecAXPY");
        removed = true;
    }
    m_statistics.translations_removed += removed;
}

void DistributedHessian::shift_diagonal(double delta)
{
    const auto start = Clock::now();
    check(MatShift(m_H, delta), "MatShift of the Newton matrix");
    check(KSPSetOperators(m_ksp, m_H, m_H), "KSPSetOperators");
    // An earlier matrix's preconditioner is no guide to this one.
    if (m_reuse) {
        m_kept = false;
        check(KSPSetReusePreconditioner(m_ksp, PETSC_FALSE), "KSPSetReusePreconditioner");
    }
    m_statistics.setup_seconds += seconds_since(start);
}

double DistributedHessian::mean_abs_diagonal() const
{
    Vec diagonal = nullptr;
    check(VecDuplicate(m_b, &diagonal), "VecDuplicate");
    check(MatGetDiagonal(m_H, diagonal), "MatGetDiagonal of the Newton matrix");
    PetscReal sum = 0;
    check(VecNorm(diagonal, NORM_1, &sum), "VecNorm");
    PetscInt size = 0;
    check(VecGetSize(diagonal, &size), "VecGetSize");
    VecDestroy(&diagonal);
    return sum / static_cast<double>(std::max<PetscInt>(1, size));
}

KSPConvergedReason DistributedHessian::solve_once(PetscInt max_iterations, bool from_x, PetscInt& iterations)
{
    PetscReal rtol = 0, abstol = 0, dtol = 0;
    PetscInt max_it = 0;
    PetscBool nonzero_guess = PETSC_FALSE;
    check(KSPGetTolerances(m_ksp, &rtol, &abstol, &dtol, &max_it), "KSPGetTolerances");
    check(KSPGetInitialGuessNonzero(m_ksp, &nonzero_guess), "KSPGetInitialGuessNonzero");
    if (max_iterations > 0 && max_iterations < max_it)
        check(KSPSetTolerances(m_ksp, rtol, abstol, dtol, max_iterations), "KSPSetTolerances");
    if (from_x) check(KSPSetInitialGuessNonzero(m_ksp, PETSC_TRUE), "KSPSetInitialGuessNonzero");
    check(KSPSolve(m_ksp, m_b, m_x), "KSPSolve");
    check(KSPSetTolerances(m_ksp, rtol, abstol, dtol, max_it), "KSPSetTolerances");
    check(KSPSetInitialGuessNonzero(m_ksp, nonzero_guess), "KSPSetInitialGuessNonzero");
    KSPConvergedReason reason = KSP_CONVERGED_ITERATING;
    check(KSPGetConvergedReason(m_ksp, &reason), "KSPGetConvergedReason");
    check(KSPGetIterationNumber(m_ksp, &iterations), "KSPGetIterationNumber");
    m_statistics.ksp_iterations += iterations;
    return reason;
}

void DistributedHessian::set_owned_entries_of_b(const VecX& free)
{
    PetscScalar* owned = nullptr;
    check(VecGetArray(m_b, &owned), "VecGetArray");
    const std::vector<int>& free_of_owned = m_numbering.free_of_owned;
    for (PetscInt g = m_begin; g < m_end; ++g) owned[g - m_begin] = free[free_of_owned[static_cast<std::size_t>(g - m_begin)]];
    check(VecRestoreArray(m_b, &owned), "VecRestoreArray");
}

VecX DistributedHessian::solve(const VecX& b)
{
    const auto start = Clock::now();
    set_owned_entries_of_b(b);

    PetscInt iterations = 0;
    KSPConvergedReason reason = KSP_CONVERGED_ITERATING;
    bool from_x = false;
    if (m_kept) {
        // An earlier matrix's preconditioner: CG may need more iterations, and stops at a cap
        // or where the preconditioner breaks down on this matrix. Then this matrix gets its own
        // and the solve goes on from CG's last iterate (from zero after a breakdown).
        const auto cap = static_cast<PetscInt>(std::ceil(REUSE_CAP * static_cast<double>(m_fresh_iterations)));
        reason = solve_once(cap, false, iterations);
        if (reason < 0) {
            m_kept = false;
            from_x = reason == KSP_DIVERGED_ITS;
            ++m_statistics.reuse_failures;
            check(KSPSetReusePreconditioner(m_ksp, PETSC_FALSE), "KSPSetReusePreconditioner");
        }
    }
    if (!m_kept) {
        reason = solve_once(0, from_x, iterations);
        ++m_statistics.preconditioner_setups;
        m_fresh_iterations = iterations;  // fewer after a warm start: the next kept one is judged stricter
    }
    m_last_iterations = iterations;
    ++m_statistics.solves;
    m_found_indefinite = reason == KSP_DIVERGED_INDEFINITE_MAT || reason == KSP_DIVERGED_INDEFINITE_PC;
    m_broke_down = reason < 0 && reason != KSP_DIVERGED_ITS;

    if (reason > 0 || reason == KSP_DIVERGED_ITS) take_free_translations_out_of_x();

    const auto scatter_start = Clock::now();
    check(VecScatterBegin(m_to_local, m_x, m_x_local, INSERT_VALUES, SCATTER_FORWARD), "VecScatterBegin");
    check(VecScatterEnd(m_to_local, m_x, m_x_local, INSERT_VALUES, SCATTER_FORWARD), "VecScatterEnd");
    m_statistics.scatter_seconds += seconds_since(scatter_start);
    m_statistics.scatter_doubles_received += m_local_ghosts;
    VecX d = VecX::Zero(b.size());
    if (reason > 0 || reason == KSP_DIVERGED_ITS) {
        const PetscScalar* local = nullptr;
        check(VecGetArrayRead(m_x_local, &local), "VecGetArrayRead");
        for (Eigen::Index k = 0; k < d.size(); ++k) d[k] = local[k];
        check(VecRestoreArrayRead(m_x_local, &local), "VecRestoreArrayRead");
    }
    if (reason < 0 && !m_warned && m_session.rank() == 0) {
        if (m_role == MatrixRole::MASS)
            warn("PETSc KSP did not converge on the consistent mass matrix ({} after {} iterations){}",
                 KSPConvergedReasons[reason], iterations, reason == KSP_DIVERGED_ITS ? ": its last iterate is used" : "");
        else
            warn("PETSc KSP did not converge ({} after {} iterations){}", KSPConvergedReasons[reason], iterations,
                 reason == KSP_DIVERGED_ITS ? ": its last iterate is used"
                 : m_found_indefinite     ? ": the Newton matrix is solved again shifted by δ·I, growing δ, as a "
                                            "serial factorization's is, or the step falls back to −g"
                                          : ": this Newton step falls back to −g");
        m_warned = true;
    }
    m_statistics.solve_seconds += seconds_since(start);
    return d;
}

}  // namespace sinew::distributed
