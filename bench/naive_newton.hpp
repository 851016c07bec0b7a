#pragma once
/// @file
/// The textbook Newton iteration for a Backward Euler step, kept only as the benchmark
/// baseline of R_naive: what users would otherwise write. Every iteration it
///   - evaluates ψ, P and ∂²ψ/∂F² one element at a time (three single-point material calls),
///   - forms the 12×12 element Hessian as the dense product W·Bᵀ(∂²ψ/∂F²)B,
///   - projects it to PSD by a numeric eigen-decomposition (clamping negative eigenvalues),
///   - pushes all 144 entries as triplets and builds the matrix with setFromTriplets (a sort),
///   - factorizes with Eigen's SimplicialLDLT from scratch (ordering included),
///   - solves, then backtracks on E with an Armijo test.
/// It minimizes the same objective as time_integration::IncrementalPotential with
/// (q₀, ṽ, c, w) = (q0, ṽ, h, 1) and the lumped mass, so its direction can be compared with
/// Sinew's. Serial, as the textbook is.

#include <sinew/common/types.hpp>
#include <sinew/materials/material.hpp>

#include <vector>

namespace sinew::bench {

class NaiveNewton {
public:
    /// A homogeneous body: one material and one parameter row for every tet.
    struct Body {
        Points X;                             ///< #V×3 rest positions
        Tets T;                               ///< #T×4 positively oriented tets
        const materials::Material* material;  ///< outlives the NaiveNewton
        std::vector<double> parameters;       ///< the material's parameter row
        double density;                       ///< kg/m³
        std::vector<bool> fixed;              ///< 3#V: fixed DOFs (held at q0)
        Vec3 gravity;                         ///< m/s²
    };

    /// @param q0  3#V base positions;  @param v_tilde  3#V predicted velocities;  @param h  step
    /// (s)
    NaiveNewton(Body body, VecX q0, VecX v_tilde, double h);

    int num_free() const { return static_cast<int>(m_free_to_full.size()); }

    /// E(v) = ½(v − ṽ)ᵀM(v − ṽ) + Σ W ψ(F(x)) − Σ mᵢ g·xᵢ, x = q0 + h v, over the free velocities.
    double energy(const VecX& v_free) const;

    struct Iteration {
        double alpha = 0;  ///< accepted step length (0: none found)
        int backtracks = 0;
        bool factored = false;
        VecX direction;  ///< the Newton direction d
    };
    /// One projected Newton iteration from v_free (updated in place on acceptance).
    Iteration iterate(VecX& v_free) const;

private:
    VecX positions(const VecX& v_free) const;

    Body m_body;
    VecX m_q0;
    VecX m_v_tilde;
    double m_h;
    std::vector<Mat3> m_Dm_inv;
    VecX m_volume;
    VecX m_vertex_mass;
    std::vector<int> m_full_to_free;
    std::vector<int> m_free_to_full;
};

}  // namespace sinew::bench
