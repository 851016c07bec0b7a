#include <sinew/materials/material.hpp>

#include <array>

#include <fmt/format.h>

#include <sinew/common/error.hpp>
#include <sinew/materials/captured.hpp>
#include <sinew/materials/corotated.hpp>
#include <sinew/materials/fung.hpp>
#include <sinew/materials/holzapfel_gasser_ogden.hpp>
#include <sinew/materials/isotropic_material.hpp>
#include <sinew/materials/linear_elasticity.hpp>
#include <sinew/materials/mooney_rivlin.hpp>
#include <sinew/materials/neo_hookean.hpp>
#include <sinew/materials/neo_hookean_isochoric.hpp>
#include <sinew/materials/ogden.hpp>
#include <sinew/materials/st_venant_kirchhoff.hpp>
#include <sinew/materials/stable_neo_hookean.hpp>

namespace sinew::materials {

namespace {

template <class Model>
std::unique_ptr<Material> make()
{
    return std::make_unique<IsotropicMaterial<Model>>();
}

struct RegistryEntry {
    std::string_view name;
    std::unique_ptr<Material> (*make)();
};

// The order of available_materials(); append new models at the end.
constexpr std::array<RegistryEntry, 11> REGISTRY{{
    {LinearElasticity::name, &make<LinearElasticity>},
    {Corotated::name, &make<Corotated>},
    {StVenantKirchhoff::name, &make<StVenantKirchhoff>},
    {NeoHookean::name, &make<NeoHookean>},
    {NeoHookeanIsochoric::name, &make<NeoHookeanIsochoric>},
    {StableNeoHookean::name, &make<StableNeoHookean>},
    {MooneyRivlin::name, &make<MooneyRivlin>},
    {Ogden::name, &make<Ogden>},
    {Fung::name, &make<Fung>},
    {HolzapfelGasserOgden::name, &make<HolzapfelGasserOgden>},
    {Captured::name, &make<Captured>},
}};

void check_row_size(const Material& material, std::span<const double> parameters)
{
    if (parameters.size() != material.num_parameters())
        fail("material '{}' takes {} parameters ({}), got {}", material.name(),
             material.num_parameters(), fmt::join(material.parameter_names(), ", "),
             parameters.size());
}

}  // namespace

double Material::psi(const Mat3& F, std::span<const double> parameters) const
{
    check_row_size(*this, parameters);
    double value = 0.0;
    MaterialBatch batch{.F = {&F, 1}, .parameters = parameters.data(), .psi = {&value, 1}};
    evaluate(batch);
    return value;
}

Mat3 Material::P(const Mat3& F, std::span<const double> parameters) const
{
    check_row_size(*this, parameters);
    Mat3 value;
    MaterialBatch batch{.F = {&F, 1}, .parameters = parameters.data(), .P = {&value, 1}};
    evaluate(batch);
    return value;
}

Mat9 Material::d2psi_dF2(const Mat3& F, std::span<const double> parameters,
                         PsdProjection projection) const
{
    check_row_size(*this, parameters);
    Mat9 value;
    MaterialBatch batch{.F = {&F, 1},
                        .parameters = parameters.data(),
                        .d2psi_dF2 = {&value, 1},
                        .projection = projection};
    evaluate(batch);
    return value;
}

std::vector<std::string> available_materials()
{
    std::vector<std::string> names;
    names.reserve(REGISTRY.size());
    for (const RegistryEntry& entry : REGISTRY) names.emplace_back(entry.name);
    return names;
}

std::unique_ptr<Material> make_material(std::string_view name)
{
    for (const RegistryEntry& entry : REGISTRY) {
        if (entry.name == name) return entry.make();
    }
    fail("unknown material '{}'; available materials: {}", name,
         fmt::join(available_materials(), ", "));
}

}  // namespace sinew::materials
