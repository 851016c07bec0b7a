#pragma once
/// @file
/// IsotropicMaterial<Model>: the Material implementation shared by every model. A model is a
/// struct of static constants and one static inline kernel (see MaterialModel); the batch
/// loop in evaluate() calls the kernel directly, so a batch costs one virtual call, not one
/// per element, and the kernel is compiled once per combination of requested outputs
/// (ψ, P, ∂²ψ/∂F²) so that nothing unrequested is computed.
///
/// Adding a model:
///     struct MyModel {
///         static constexpr std::string_view name = "my_model";
///         static constexpr std::string_view description = "ψ = …";
///         static constexpr std::array<std::string_view, 2> parameter_names{"mu", "lambda"};
///         static constexpr bool tolerates_inversion = true;
///         static constexpr bool normalized_at_rest = true;
///         static std::array<double, 2> parameters_from_lame(double mu, double lambda);
///         static SmallStrainModuli small_strain_moduli(const double* p);
///         static std::string check_moduli(const double* p);  // p already known finite
///         static void evaluate(const Mat3& F, const double* p, double* psi, Mat3* P, Mat9* H);
///     };
/// then register IsotropicMaterial<MyModel> in material.cpp.
///
/// PSD projection: a model may provide
///     static void project_hessian(const Mat3& F, const double* p, Mat9& H, PsdProjection how);
/// (e.g. an analytic eigensystem); without one, the numeric project_psd() is used. A model with
/// the closed-form eigensystem of singular_value_eigensystem.hpp also provides
///     static SingularValueSpectrum singular_value_spectrum(const Vec3& sigma, const double* p);
/// which Material::hessian_eigensystem() exposes for checks.
///
/// Parameters a scene may leave out: a model may provide
///     static std::optional<double> parameter_default(std::size_t index);
/// (Material::parameter_default()); without one, every parameter is required.

#include <array>
#include <concepts>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <sinew/common/types.hpp>
#include <sinew/materials/material.hpp>
#include <sinew/materials/polar_decomposition.hpp>
#include <sinew/materials/psd_projection.hpp>
#include <sinew/materials/singular_value_eigensystem.hpp>

namespace sinew::materials {

/// What IsotropicMaterial needs from a model struct (see the file comment).
/// `evaluate(F, p, psi, P, H)` writes ψ(F), P(F), ∂²ψ/∂F²(F) (vec convention, unprojected) to
/// whichever of psi, P, H is non-null, for the parameter row p; it must not allocate.
template <class Model>
concept MaterialModel = requires(const Mat3& F, const double* p, double* psi, Mat3* P, Mat9* H) {
    { Model::name } -> std::convertible_to<std::string_view>;
    { Model::description } -> std::convertible_to<std::string_view>;
    { std::span<const std::string_view>(Model::parameter_names) };
    { Model::tolerates_inversion } -> std::convertible_to<bool>;
    { Model::normalized_at_rest } -> std::convertible_to<bool>;
    { Model::parameters_from_lame(1.0, 1.0) };
    { Model::small_strain_moduli(p) } -> std::same_as<SmallStrainModuli>;
    { Model::check_moduli(p) } -> std::same_as<std::string>;
    { Model::evaluate(F, p, psi, P, H) };
};

/// A model that projects its own Hessian (extension point for analytic eigensystems).
template <class Model>
concept HasAnalyticProjection =
    requires(const Mat3& F, const double* p, Mat9& H, PsdProjection how) {
        { Model::project_hessian(F, p, H, how) };
    };

/// A model that gives the eigenvalues of ∂²ψ/∂F² in the singular values of F (Smith, de Goes,
/// Kim 2019; singular_value_eigensystem.hpp).
template <class Model>
concept HasSingularValueSpectrum = requires(const Vec3& sigma, const double* p) {
    { Model::singular_value_spectrum(sigma, p) } -> std::same_as<SingularValueSpectrum>;
};

/// A model some of whose parameters have defaults (Material::parameter_default()).
template <class Model>
concept HasParameterDefaults = requires(std::size_t index) {
    { Model::parameter_default(index) } -> std::same_as<std::optional<double>>;
};

/// Empty if all `names.size()` entries of `parameters` are finite, else a message naming the
/// first non-finite one.
std::string non_finite_parameter_problem(std::span<const std::string_view> names,
                                         const double* parameters);

/// Throws Error unless every requested output of `batch` has batch.F.size() entries and the
/// parameters pointer is set when the batch is non-empty.
void check_batch_sizes(const MaterialBatch& batch);

/// The Material of a model struct (see MaterialModel). Stateless and thread-safe.
template <MaterialModel Model>
class IsotropicMaterial final : public Material {
public:
    /// Entries of a parameter row.
    static constexpr std::size_t NUM_PARAMETERS = Model::parameter_names.size();

    std::string_view name() const override { return Model::name; }
    std::string_view description() const override { return Model::description; }
    std::span<const std::string_view> parameter_names() const override
    {
        return Model::parameter_names;
    }
    std::vector<double> parameters_from_lame(double mu, double lambda) const override
    {
        const auto row = Model::parameters_from_lame(mu, lambda);
        return {row.begin(), row.end()};
    }
    SmallStrainModuli small_strain_moduli(const double* parameters) const override
    {
        return Model::small_strain_moduli(parameters);
    }
    std::string check_parameters(const double* parameters) const override
    {
        std::string problem = non_finite_parameter_problem(Model::parameter_names, parameters);
        return problem.empty() ? Model::check_moduli(parameters) : problem;
    }
    bool tolerates_inversion() const override { return Model::tolerates_inversion; }
    bool normalized_at_rest() const override { return Model::normalized_at_rest; }
    std::optional<double> parameter_default(std::size_t index) const override
    {
        if constexpr (HasParameterDefaults<Model>) {
            return Model::parameter_default(index);
        } else {
            (void)index;
            return std::nullopt;
        }
    }
    bool has_analytic_projection() const override { return HasAnalyticProjection<Model>; }
    std::optional<HessianEigensystem> hessian_eigensystem(const Mat3& F,
                                                          const double* parameters) const override
    {
        if constexpr (HasSingularValueSpectrum<Model>) {
            const RotationVariantSvd svd = rotation_variant_svd(F);
            return materials::hessian_eigensystem(
                svd, Model::singular_value_spectrum(svd.sigma, parameters));
        } else {
            (void)F;
            (void)parameters;
            return std::nullopt;
        }
    }

    /// Serial loop over the batch (callers parallelize over batches). Throws Error if a
    /// requested output has the wrong size.
    void evaluate(const MaterialBatch& batch) const override
    {
        check_batch_sizes(batch);
        const int requested = (batch.psi.empty() ? 0 : 1) | (batch.P.empty() ? 0 : 2) |
                              (batch.d2psi_dF2.empty() ? 0 : 4);
        switch (requested) {
        case 1: evaluate_all<true, false, false>(batch); break;
        case 2: evaluate_all<false, true, false>(batch); break;
        case 3: evaluate_all<true, true, false>(batch); break;
        case 4: evaluate_all<false, false, true>(batch); break;
        case 5: evaluate_all<true, false, true>(batch); break;
        case 6: evaluate_all<false, true, true>(batch); break;
        case 7: evaluate_all<true, true, true>(batch); break;
        default: break;  // nothing requested
        }
    }

    /// ∂²ψ/∂F² at F made PSD as asked: the model's own projection if it has one, else the
    /// numeric eigen-clamp project_psd().
    static void project_hessian(const Mat3& F, const double* parameters, Mat9& H,
                                PsdProjection how)
    {
        if (how == PsdProjection::NONE) return;
        if constexpr (HasAnalyticProjection<Model>) {
            Model::project_hessian(F, parameters, H, how);
        } else {
            (void)F;
            (void)parameters;
            project_psd(H, how);
        }
    }

private:
    // The null pointers are compile-time constants after inlining, so the kernel's branches on
    // them disappear: each instantiation computes only what it writes.
    template <bool WANT_PSI, bool WANT_P, bool WANT_H>
    static void evaluate_all(const MaterialBatch& batch)
    {
        const std::size_t n = batch.F.size();
        for (std::size_t e = 0; e < n; ++e) {
            const double* p = batch.parameters + e * NUM_PARAMETERS;
            double* psi = nullptr;
            Mat3* P = nullptr;
            Mat9* H = nullptr;
            if constexpr (WANT_PSI) psi = &batch.psi[e];
            if constexpr (WANT_P) P = &batch.P[e];
            if constexpr (WANT_H) H = &batch.d2psi_dF2[e];
            Model::evaluate(batch.F[e], p, psi, P, H);
            if constexpr (WANT_H) project_hessian(batch.F[e], p, *H, batch.projection);
        }
    }
};

}  // namespace sinew::materials
