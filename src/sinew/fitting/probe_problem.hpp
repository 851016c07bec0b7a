#pragma once
/// @file
/// The simulate-and-compare pipeline of material fitting: each probe measurement simulated
/// quasi-statically on a scene whose materials carry Young's moduli E_k = exp(θ_k), and its
/// residuals (marker positions and probe force, divided by their σ) with their exact Jacobian
/// with respect to θ from forward sensitivities of the equilibrium (docs/fitting.md).
///
///     ProbeProblem problem(scene, measurements, Grouping::PER_REGION);
///     VecX theta = problem.initial_theta();
///     ProbeEvaluation e = problem.evaluate(theta, true);   // e.residuals, e.jacobian
///
/// Equilibrium: g(x, θ) = ∇V(x; θ) = 0 on the free DOFs F (the probe's footprint P moves with
/// the probe). For the supported models ψ is linear in E at fixed ν, so ∂g/∂θ_k = E_k ∂g/∂E_k
/// is exactly the elastic gradient of group k's elements, and H_FF ∂x_F/∂θ = −∂g_F/∂θ (H the
/// exact Hessian at equilibrium). ψ is linear in (μ, λ) too, so ∂g/∂ν at fixed E is
/// g_μ ∂μ/∂ν + g_λ ∂λ/∂ν with g_μ, g_λ the gradients at unit μ, λ. The probe's reaction f = d·Σ_P g_P has
/// ∂f/∂θ = d·Σ_P (H_PF ∂x_F/∂θ + ∂g_P/∂θ). Each residual is linear in x, r = Gᵀx_F + …, so
/// ∂r/∂θ = −Gᵀ H_FF⁻¹ ∂g_F/∂θ (+ the force's direct term): forward sensitivities solve with one
/// right-hand side per parameter, the adjoint form with one per residual; whichever is fewer is
/// used, with the same factorization of H_FF.

#include <memory>
#include <string>
#include <vector>

#include <sinew/common/ensemble.hpp>
#include <sinew/fitting/measurements.hpp>
#include <sinew/mesh/tet_mesh.hpp>
#include <sinew/scene/scene.hpp>

namespace sinew::fitting {

/// How the scene's materials share fitted parameters.
enum class Grouping {
    PER_REGION,   ///< one Young's modulus per material entry of the scene (its region or selector)
    HOMOGENEOUS,  ///< one Young's modulus for the whole body
    PER_ELEMENT,  ///< one per tet of some material entries (Parametrization), one per other entry
};

/// How the fitted parameters are laid out over the body.
struct Parametrization {
    Grouping grouping = Grouping::PER_REGION;
    /// PER_ELEMENT: the material entries whose tets get one parameter each (all when empty).
    std::vector<int> elements_of;
    /// PER_ELEMENT: the most parameters allowed (the fit's Gauss–Newton matrices are dense p×p).
    int max_parameters = 4000;
    /// Also fit one Poisson's ratio ν shared by every fitted material: the last parameter, ν
    /// itself (not its log), starting from the tet-weighted mean of the scene's values.
    bool poisson_ratio = false;
};

/// A fitted parameter: the Young's modulus shared by some of the scene's material entries, or
/// of one tet.
struct ParameterGroup {
    std::string name;            ///< "material_0", …, "body", or "element_17"
    std::vector<int> materials;  ///< indices into scene.materials
    double initial_youngs_modulus = 0;
    int num_elements = 0;        ///< tets whose material ends up in this group
    int element = -1;            ///< the tet, for a parameter of one tet (PER_ELEMENT)
    /// The shared Poisson's ratio (Parametrization::poisson_ratio): its θ is ν, and
    /// initial_youngs_modulus holds the initial ν.
    bool poisson_ratio = false;
};

/// One simulated measurement.
struct ProbeResult {
    std::vector<Vec3> marker_positions;  ///< simulated marker positions, one per marker
    double force = 0;                    ///< probe force along its direction (N)
    std::vector<int> footprint;          ///< vertices that the probe moves or loads
    VecX x;                              ///< equilibrium positions (3#V)
};

/// Residuals of the measurements evaluated, in measurement order: per marker 3 entries
/// (simulated − measured)/σ, then the force residual (simulated − measured)/σ_f when the
/// measurement has a force; the Jacobian has one column per parameter (θ = log E).
struct ProbeEvaluation {
    VecX residuals;
    MatX jacobian;  ///< residuals × parameters; empty unless asked for
    std::vector<ProbeResult> results;
    std::vector<int> measurements;  ///< which measurements, in the order of the residuals
    int back_solves = 0;            ///< triangular solves with the factorizations, for the Jacobian
};

/// Quasi-static probe simulations of one scene.
class ProbeProblem {
public:
    /// @param scene  the scene (its mesh, fixed and prescribed vertices, loads, materials)
    /// @param set  measurements; markers given by rest position are located here
    /// @param grouping  how the materials share parameters
    /// Throws SceneError naming a material whose model is not linear in E at fixed ν or that
    /// gives Lamé or model parameters instead of youngs_modulus and poisson_ratio, and Error for
    /// a scene with contact; InputError for measurements that do not fit the mesh (an empty
    /// probe footprint, a marker outside it).
    ProbeProblem(const scene::Scene& scene, MeasurementSet set, Grouping grouping);
    /// The same with a parametrization; for PER_ELEMENT also throws SceneError naming
    /// /fit/elements_of for an entry that does not exist and /fit/max_parameters when the
    /// parameters would be more than max_parameters (with the memory the fit would need).
    ProbeProblem(const scene::Scene& scene, MeasurementSet set, const Parametrization& parametrization);
    ~ProbeProblem();
    ProbeProblem(const ProbeProblem&) = delete;
    ProbeProblem& operator=(const ProbeProblem&) = delete;

    int num_parameters() const { return static_cast<int>(m_groups.size()); }
    const std::vector<ParameterGroup>& groups() const { return m_groups; }
    const MeasurementSet& measurements() const { return m_set; }
    const mesh::TetMesh& mesh() const;
    /// Group index of each tet (#T).
    const VecXi& group_of_element() const { return m_group_of_element; }
    /// Per tet, the parameter it has on its own (a PER_ELEMENT group), or −1 (#T); the
    /// regularizer's pairs are between these.
    std::vector<int> own_parameter_of_element() const;
    /// log of each group's initial Young's modulus (the scene's values); the initial ν for the
    /// Poisson's ratio parameter.
    VecX initial_theta() const;
    /// The physical value of each parameter at θ: E = exp θ (Pa), or ν = θ.
    VecX parameter_values(const VecX& theta) const;
    /// Their standard deviations from those of θ (delta method): E σ(θ), or σ(θ) for ν.
    VecX parameter_std(const VecX& theta, const VecX& theta_std) const;
    /// Index of the Poisson's ratio parameter, or −1.
    int poisson_parameter() const { return m_poisson_parameter; }

    /// Simulates the measurements `which` (all when empty) with E = exp(theta) and returns
    /// their residuals, and the Jacobian when `with_jacobian`. Throws Error naming the first
    /// measurement (in the order of `which`) whose equilibrium did not converge. Under an
    /// ensemble of several ranks (use_ensemble) the measurements' solves are spread over the
    /// ranks and every rank returns the same evaluation, bit for bit; every rank must call it
    /// with the same arguments.
    ProbeEvaluation evaluate(const VecX& theta, bool with_jacobian, const std::vector<int>& which = {});

    /// Simulates measurement `index` on the scene's own materials (the ground truth of
    /// capture-synth), without sensitivities.
    ProbeResult simulate_scene_materials(int index);

    /// Equilibrium solves done so far (by all ranks of the ensemble together).
    int simulations() const { return m_simulations; }

    /// Spreads evaluate()'s equilibrium solves over the ranks of `ensemble` (each rank
    /// solves serially the measurements it takes from the ensemble's queue); null: this process
    /// solves them all. The ensemble must outlive its use here.
    void use_ensemble(const Ensemble* ensemble) { m_ensemble = ensemble; }

private:
    struct Impl;
    ProbeResult solve(int index, const scene::Scene& materials_scene, bool with_jacobian, MatX* jacobian,
                      int* back_solves);
    scene::Scene scene_with(const VecX& theta) const;

    scene::Scene m_scene;
    MeasurementSet m_set;
    std::vector<ParameterGroup> m_groups;
    std::vector<int> m_group_of_material;
    VecXi m_group_of_element;
    std::unique_ptr<Impl> m_impl;
    std::vector<VecX> m_warm;  ///< last equilibrium of each measurement (warm starts)
    int m_poisson_parameter = -1;
    VecX m_theta;  ///< θ of the evaluation under way (the ν sensitivities need E and ν)
    int m_simulations = 0;
    const Ensemble* m_ensemble = nullptr;
};

/// The probe's footprint: boundary vertices within `radius` of `contact` that are not fixed.
/// @param X  #V×3 rest positions;  @param boundary  #F×3 boundary triangles
/// @param fixed  3#V flags of DOFs fixed by the scene
std::vector<int> probe_footprint(const Points& X, const Triangles& boundary, const std::vector<bool>& fixed,
                                 const Vec3& contact, double radius);

}  // namespace sinew::fitting
