#pragma once
/// @file
/// The interface of a hyperelastic material model: energy density ψ(F), first Piola–Kirchhoff
/// stress P = ∂ψ/∂F and its derivative ∂²ψ/∂F² (9×9 in the vec(F) column-major convention of
/// docs/conventions.md). Models know nothing of meshes: they map deformation gradients and a
/// row of per-element parameters to ψ, P and ∂²ψ/∂F².
///
/// Heterogeneity is the normal case: every element carries its own parameter row. The hot
/// loops call evaluate() once per batch of elements, so no virtual call is paid per element.
///
/// Example:
///     auto material = sinew::materials::make_material("neo_hookean");
///     std::vector<double> p = material->parameters_from_lame(mu, lambda);
///     double psi = material->psi(F, p);          // energy density at F
///     Mat3 P = material->P(F, p);                 // stress
///     Mat9 H = material->d2psi_dF2(F, p, PsdProjection::CLAMP);  // PSD-projected Hessian

#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <sinew/common/types.hpp>
#include <sinew/materials/psd_projection.hpp>  // PsdProjection, HessianEigensystem

namespace sinew::materials {

/// Shear modulus G and bulk modulus K of a model's small-strain (linearized) limit.
struct SmallStrainModuli {
    double shear;
    double bulk;
};

/// One batched evaluation: n deformation gradients and their parameter rows in; whatever
/// outputs are non-empty get filled. Outputs that are requested must have size n.
struct MaterialBatch {
    std::span<const Mat3> F{};          ///< n deformation gradients
    const double* parameters = nullptr; ///< n × num_parameters(), row-major (row e for F[e])
    std::span<double> psi{};            ///< out: n energy densities (+∞ where the model forbids F)
    std::span<Mat3> P{};                ///< out: n first Piola–Kirchhoff stresses ∂ψ/∂F
    std::span<Mat9> d2psi_dF2{};        ///< out: n Hessians ∂²ψ/∂F², projected as asked
    PsdProjection projection = PsdProjection::NONE;
};

/// A hyperelastic material model. Implementations are stateless; parameters come per call.
class Material {
public:
    virtual ~Material() = default;

    /// Registry name, e.g. "neo_hookean" (see available_materials()).
    virtual std::string_view name() const = 0;
    /// One line with the energy density formula, for `sinew list` and the docs.
    virtual std::string_view description() const = 0;
    /// Names of the model's own parameters, in the order of a parameter row.
    virtual std::span<const std::string_view> parameter_names() const = 0;
    std::size_t num_parameters() const { return parameter_names().size(); }

    /// The model's parameter row whose small-strain limit is linear elasticity with Lamé
    /// parameters (mu, lambda). Each model documents its mapping.
    virtual std::vector<double> parameters_from_lame(double mu, double lambda) const = 0;
    /// Shear and bulk moduli of the small-strain limit of a parameter row.
    virtual SmallStrainModuli small_strain_moduli(const double* parameters) const = 0;
    /// Empty if the row is admissible, else a message naming the bad parameter and why.
    virtual std::string check_parameters(const double* parameters) const = 0;
    /// True if ψ stays finite for det F ≤ 0 (the model tolerates inverted elements).
    virtual bool tolerates_inversion() const = 0;
    /// True if ψ(I) = 0 and P(I) = 0 for every admissible parameter row.
    virtual bool normalized_at_rest() const { return true; }
    /// The value a parameter takes where a scene gives neither a Lamé pair nor that parameter,
    /// or std::nullopt if it must be given (every parameter of most models; the unused example
    /// slots of "captured" default to absent).
    /// @param index  position of the parameter in a parameter row
    virtual std::optional<double> parameter_default(std::size_t index) const
    {
        (void)index;
        return std::nullopt;
    }

    /// Batched evaluation, the hot path. Thread-safe.
    virtual void evaluate(const MaterialBatch& batch) const = 0;

    /// True if the PSD projection of ∂²ψ/∂F² is computed from a closed-form eigensystem
    /// (singular_value_eigensystem.hpp), false if by the numeric eigen-clamp project_psd().
    virtual bool has_analytic_projection() const { return false; }
    /// The closed-form eigensystem ∂²ψ/∂F² = Q diag(λ) Qᵀ at F of a model that has one (the one
    /// its projection uses; for checks and analysis, not the hot path), else std::nullopt.
    /// @param F           deformation gradient
    /// @param parameters  a parameter row, num_parameters() entries
    virtual std::optional<HessianEigensystem> hessian_eigensystem(const Mat3& F,
                                                                  const double* parameters) const
    {
        (void)F;
        (void)parameters;
        return std::nullopt;
    }

    /// Single-point conveniences over evaluate() (tests, bindings, tools).
    /// `parameters` must have num_parameters() entries.
    double psi(const Mat3& F, std::span<const double> parameters) const;
    Mat3 P(const Mat3& F, std::span<const double> parameters) const;
    Mat9 d2psi_dF2(const Mat3& F, std::span<const double> parameters,
                   PsdProjection projection = PsdProjection::NONE) const;
};

/// Names accepted by make_material(), in a stable order: "linear", "corotated", "stvk",
/// "neo_hookean", "neo_hookean_isochoric", "stable_neo_hookean", and the tissue models
/// "mooney_rivlin", "ogden", "fung", "holzapfel_gasser_ogden", and the captured, strain-dependent
/// blend "captured" (each model's formula and parameters are documented in its header:
/// linear_elasticity.hpp, corotated.hpp, st_venant_kirchhoff.hpp, neo_hookean.hpp,
/// neo_hookean_isochoric.hpp, stable_neo_hookean.hpp, mooney_rivlin.hpp, ogden.hpp, fung.hpp,
/// holzapfel_gasser_ogden.hpp, captured.hpp).
std::vector<std::string> available_materials();

/// The model registered under `name`. Throws Error listing the available names if unknown.
std::unique_ptr<Material> make_material(std::string_view name);

}  // namespace sinew::materials
