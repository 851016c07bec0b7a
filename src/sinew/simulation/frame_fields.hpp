#pragma once
/// @file
/// The mechanical fields a frame's .vtu carries beyond positions and energies: Cauchy stress, von
/// Mises stress, Green–Lagrange strain per tet, and the elastic force on each vertex.

#include <vector>

#include <sinew/output/vtu_writer.hpp>
#include <sinew/simulation/model.hpp>

namespace sinew::simulation {

/// Appends, for elements with deformation gradients F and first Piola–Kirchhoff stresses P
/// (one of each per element, in the order the fields are to have):
/// - cell "cauchy_stress" (9 components, row-major σ = P Fᵀ / J, Pa; symmetric for the
///   isotropic hyperelastic models),
/// - cell "von_mises" (√(3/2 s:s), s = σ − tr(σ)/3 I, Pa),
/// - cell "green_strain" (9 components, E = ½(FᵀF − I)).
void add_stress_fields(const std::vector<Mat3>& F, const std::vector<Mat3>& P, std::vector<output::Field>& cell_fields);

/// Point "elastic_force" (3 components, −∂V_el/∂x, N; on fixed vertices the reaction of the
/// body on its supports) from the elastic energy's gradient (3#V).
output::Field elastic_force_field(const VecX& elastic_gradient);

/// Appends the material parameters, one cell field per name of Model::parameter_fields()
/// ("parameter_<name>", NaN on tets whose model lacks it; "shear_modulus", "bulk_modulus" in
/// Pa) and "density" (kg/m³), so that heterogeneous bodies can be inspected in ParaView.
void add_parameter_fields(const Model& model, std::vector<output::Field>& cell_fields);

}  // namespace sinew::simulation
