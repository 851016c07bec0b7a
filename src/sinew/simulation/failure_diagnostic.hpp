#pragma once
/// @file
/// What a run that stops on a failed step tells its user: the elements most likely to be the
/// cause (smallest volume ratio J = det F, largest energy density ψ), where they are, and how
/// many elements are inverted or non-finite, at the positions where the solve gave up.
///
/// Example:
///     const FailureDiagnostic d = diagnose_elements(model, report.failed_positions);
///     std::fprintf(stderr, "%s", describe(d).c_str());   // also in summary.json: to_json(d)

#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <sinew/simulation/model.hpp>

namespace sinew::simulation {

struct ElementDiagnostic {
    int element = -1;
    int material = -1;             ///< index of the element's material assignment in the scene
    double volume_ratio = 0;       ///< J = det F (≤ 0: inverted; NaN: non-finite positions)
    double energy_density = 0;     ///< ψ(F) (J/m³); +∞ where the model forbids F
    Vec3 rest_centroid = Vec3::Zero();
    Vec3 centroid = Vec3::Zero();  ///< at the diagnosed positions
};

struct FailureDiagnostic {
    /// Up to `count` elements each: ascending J, and descending ψ (non-finite ψ first).
    std::vector<ElementDiagnostic> smallest_volume_ratio;
    std::vector<ElementDiagnostic> largest_energy_density;
    int inverted_elements = 0;     ///< J ≤ 0
    int non_finite_elements = 0;   ///< F or ψ not finite (ψ = +∞ of a barrier model included)
    int non_finite_vertices = 0;   ///< vertices with a non-finite coordinate
};

/// Diagnoses the elements of `model` at full positions `q` (3#V). Never throws on non-finite
/// input: that is what it is for. The model's elastic energy must have every element
/// (Model::elastic_is_whole).
FailureDiagnostic diagnose_elements(const Model& model, const VecX& q, int count = 5);

/// The same from every element's volume ratio J (NaN where F is not finite), energy density ψ
/// and material assignment, in mesh order, however they were had (a distributed run gathers
/// them from its ranks).
FailureDiagnostic diagnose_elements(const Model& model, const VecX& q, std::span<const double> J,
                                    std::span<const double> psi, std::span<const int> material, int count = 5);

/// The same with every element's rest and current centroid given too (3 coordinates per
/// element, mesh order), for a model whose mesh keeps some elements only
/// (Model::keep_mesh_elements_of_elastic); empty spans: taken from the mesh, which must be whole.
FailureDiagnostic diagnose_elements(const Model& model, const VecX& q, std::span<const double> J,
                                    std::span<const double> psi, std::span<const int> material,
                                    std::span<const double> rest_centroids, std::span<const double> centroids,
                                    int count = 5);

/// J = det F per element, NaN where F is not finite (the first input of the diagnosis).
std::vector<double> volume_ratios(const std::vector<Mat3>& F);

nlohmann::json to_json(const FailureDiagnostic& diagnostic);

/// A few lines for the terminal, each element with its index, J, ψ and rest location.
std::string describe(const FailureDiagnostic& diagnostic);

}  // namespace sinew::simulation
