#pragma once
/// @file
/// The Newton system H d = −g as a PETSc MPIAIJ matrix over the ranks, and its solution by KSP
/// (conjugate gradients with GAMG by default; every choice can be changed by PETSc options).
///
/// H is the sum of the ranks' shares. A rank's share is the matrix the serial step objective
/// assembles on the rank's share pattern (hessian_share()): its elements' elastic, mass and
/// damping blocks, and the diagonal blocks of the vertices it owns (springs, contact,
/// friction). prepare() adds every rank's share with ADD_VALUES, PETSc moving the entries of
/// rows owned elsewhere at assembly. The matrix is preallocated once, from the ranks' share
/// patterns (PETSc's MATPREALLOCATOR gathers each owned row's columns from every rank that
/// touches it), so no rank needs the whole body's pattern and no assembly allocates.

#include <array>
#include <span>
#include <vector>

#include <petscksp.h>

#include <sinew/distributed/partition.hpp>
#include <sinew/distributed/session.hpp>
#include <sinew/fem/hessian_pattern.hpp>
#include <sinew/optimization/linear_solver.hpp>

namespace sinew::distributed {

/// KSP defaults of the distributed path (PETSc options override them).
inline constexpr double DEFAULT_KSP_RTOL = 1e-10;  ///< ‖b − H d‖₂ ≤ rtol·‖b‖₂ (unpreconditioned norm)
inline constexpr int DEFAULT_KSP_MAX_ITERATIONS = 10000;
/// With the preconditioner reused (/solver/reuse_factorization): an earlier matrix's is kept for
/// the next matrix while CG, preconditioned by it, needed at most REUSE_GROWTH × the iterations
/// of the last solve with a fresh one. GAMG's set-up costs about one solve's iterations, so a
/// kept preconditioner pays while it costs fewer than about twice a fresh one's iterations.
inline constexpr double REUSE_GROWTH = 1.5;
/// A solve with a kept preconditioner stops at REUSE_CAP × a fresh solve's iterations (or when
/// CG breaks down) and is redone with a preconditioner of its own matrix.
inline constexpr double REUSE_CAP = 3.0;

/// Counters for the scaling study.
struct SolveStatistics {
    int solves = 0;
    long ksp_iterations = 0;  ///< every KSP iteration, a solve redone after a kept preconditioner's included
    int preconditioner_setups = 0;  ///< solves with a preconditioner of their own matrix
    int reuse_failures = 0;  ///< solves with a kept preconditioner that had to be redone
    int translations_removed = 0;  ///< solves whose result had a free rigid translation taken out
    double setup_seconds = 0;  ///< zeroing the matrix, KSPSetOperators
    double solve_seconds = 0;  ///< KSPSolve (including the preconditioner's setup) and the scatter below
    double scatter_seconds = 0;  ///< each solution scattered to the rank's element DOFs
    double scatter_doubles_received = 0;  ///< their entries other ranks own (the rank's ghosts)
    double element_assembly_seconds = 0;  ///< the shares' insertion and assembly (with the ghost rows' communication)
};

/// What a DistributedHessian's matrix is, for what its warnings say a failed solve leads to.
enum class MatrixRole {
    NEWTON,  ///< a Newton matrix: a failed solve is shifted or falls back to −g
    MASS,    ///< a consistent mass's M_ff: a failed solve ends the run (AccelerationSolver)
};

class DistributedHessian {
public:
    /// @param session  the run's PETSc session (outlives this)
    /// @param pattern  the rank's share pattern (hessian_share()) on the rank's DOF map, whose
    ///        free DOFs are those of the rank's elements' vertices (outlives this)
    /// @param numbering  rank_numbering() of that DOF map (outlives this)
    /// @param rest_positions  3#V rest positions, for GAMG's rigid-body modes (null: none)
    /// @param reuse_preconditioner  keep an earlier matrix's preconditioner while it serves
    /// (REUSE_GROWTH, REUSE_CAP); otherwise each matrix gets its own
    /// @param role  what the matrix is (its warnings)
    DistributedHessian(const Session& session, const fem::HessianPattern& pattern, const RankNumbering& numbering,
                       const VecX* rest_positions = nullptr, bool reuse_preconditioner = false,
                       MatrixRole role = MatrixRole::NEWTON);
    ~DistributedHessian();
    DistributedHessian(const DistributedHessian&) = delete;
    DistributedHessian& operator=(const DistributedHessian&) = delete;

    /// H ← Σ over ranks of each rank's `share` (upper triangle, CSC over the pattern's free DOFs,
    /// laid out by the rank's share pattern or a superset of it within the
    /// preallocated structure), ready to solve. Collective. Throws Error naming PETSc's call
    /// when it fails (an entry outside the preallocated structure, on this rank alone perhaps):
    /// a failure is not the indefinite matrix a serial factorization reports (CG finds that in
    /// solve(), on every rank alike), and a rank that throws ends the job (Session::end_job)
    /// instead of leaving the others in the assembly.
    void prepare(const optimization::SparseMatrix& share);
    /// H ← H + δ·I, ready to solve with a preconditioner of its own. Collective: the shift the
    /// minimizer tries on a matrix CG found not positive definite, on the assembled matrix (a
    /// shift of the shares would add δ to an interface DOF's diagonal once per rank).
    void shift_diagonal(double delta);
    /// The mean |H_jj| over every free DOF, the same on every rank. Collective.
    double mean_abs_diagonal() const;
    /// From now on each matrix prepare() sums is searched for the rigid translations it leaves
    /// free (H t = 0: a quasi-static body nothing holds along an axis), and solve() takes them
    /// out of its result where the right-hand side has none (H d = b is then solved by every
    /// d + c·t). CG preconditioned by GAMG otherwise leaves an arbitrary part of them in d,
    /// where the serial run's shifted factorization, (H + δI)⁻¹b, has none, and the ranks'
    /// equilibrium drifts from the serial one along the free axis. Collective.
    void remove_free_translations();
    /// d with H d = b, both in the pattern's free numbering: the free DOFs of the rank's
    /// elements (its owned DOFs and its ghosts; b read on those it owns), d the same there on
    /// every rank that holds them. That is all a step objective reads (its gradient sums reach
    /// no others either), so no rank receives the whole direction. A KSP that
    /// stops at its iteration cap returns its last iterate (a descent direction of an SPD
    /// system); one that breaks down returns zero, which the minimizer replaces by −g (after
    /// shifts of H's diagonal, where CG found it indefinite: found_indefinite()). Collective.
    VecX solve(const VecX& b);
    /// Whether the last solve found H or its preconditioner not positive definite.
    bool found_indefinite() const { return m_found_indefinite; }
    /// Whether the last solve returned zero (KSP broke down, not at its iteration cap).
    bool broke_down() const { return m_broke_down; }

    const SolveStatistics& statistics() const { return m_statistics; }
    bool reuses_preconditioner() const { return m_reuse; }

private:
    /// KSPSolve of m_b into m_x, at most `max_iterations` (≤ 0: KSP's own limit) from zero or,
    /// with `from_x`, from m_x. Returns the reason; `iterations` is set.
    KSPConvergedReason solve_once(PetscInt max_iterations, bool from_x, PetscInt& iterations);
    /// m_b's entries (the rank's owned DOFs) from a free vector in the pattern's numbering.
    void set_owned_entries_of_b(const VecX& free);
    /// m_free_translations from the assembled H (remove_free_translations()).
    void find_free_translations();
    /// m_x less its parts along the free translations that m_b has none of.
    void take_free_translations_out_of_x();

    const Session& m_session;
    const RankNumbering& m_numbering;  // the pattern's free DOFs in the distributed numbering
    std::vector<char> m_component_of_owned;  // x, y or z (0–2) of each owned row (the translations)
    PetscInt m_begin = 0;  // owned rows [m_begin, m_end) in the distributed numbering
    PetscInt m_end = 0;
    Mat m_H = nullptr;  // Σ of the ranks' shares
    KSP m_ksp = nullptr;
    Vec m_b = nullptr;
    Vec m_x = nullptr;
    int m_local_ghosts = 0;         // the pattern's free DOFs that another rank owns
    Vec m_x_local = nullptr;        // m_x's entries at the pattern's free DOFs (solve())
    VecScatter m_to_local = nullptr;
    std::array<Vec, 3> m_translations{};  // unit rigid translations along x, y, z (remove_free_translations())
    std::vector<int> m_free_translations;  // the axes the last prepared H leaves free
    Vec m_work = nullptr;                  // H t
    bool m_warned = false;
    bool m_found_indefinite = false;
    bool m_broke_down = false;
    bool m_reuse = false;  // keep earlier matrices' preconditioners while they serve
    MatrixRole m_role = MatrixRole::NEWTON;
    bool m_kept = false;  // the next solve uses an earlier matrix's preconditioner
    PetscInt m_fresh_iterations = 0;  // CG iterations of the last solve with its own preconditioner
    PetscInt m_last_iterations = 0;  // CG iterations of the last solve
    SolveStatistics m_statistics;
};

/// The optimizer's LinearSolver face of a DistributedHessian ("petsc"): analysis is done once
/// at construction, factorize() is prepare() (always true: a PETSc failure throws; whether H
/// is positive definite, CG finds out in solve()), solve() is solve(). A diagonal shift goes
/// onto the assembled matrix, which the next factorize() then solves with as it is.
class PetscLinearSolver final : public optimization::LinearSolver {
public:
    explicit PetscLinearSolver(DistributedHessian& hessian) : m_hessian(hessian) {}
    std::string_view name() const override { return "petsc"; }
    void analyze_pattern(const optimization::SparseMatrix& /*A*/) override {}
    bool factorize(const optimization::SparseMatrix& A) override
    {
        if (!m_shifted) m_hessian.prepare(A);
        m_shifted = false;
        return true;
    }
    VecX solve(const VecX& b) const override { return m_hessian.solve(b); }
    bool solve_found_indefinite() const override { return m_hessian.found_indefinite(); }
    bool solve_broke_down() const override { return m_hessian.broke_down(); }
    double mean_abs_diagonal(const optimization::SparseMatrix& /*A*/) const override
    {
        return m_hessian.mean_abs_diagonal();
    }
    void add_to_diagonal(optimization::SparseMatrix& /*A*/, double delta) override
    {
        m_hessian.shift_diagonal(delta);
        m_shifted = true;
    }

private:
    DistributedHessian& m_hessian;
    bool m_shifted = false;  // the assembled matrix was shifted since the last factorize()
};

}  // namespace sinew::distributed
