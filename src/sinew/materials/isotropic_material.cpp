#include <sinew/materials/isotropic_material.hpp>

#include <cmath>

#include <fmt/format.h>

#include <sinew/common/error.hpp>

namespace sinew::materials {

std::string non_finite_parameter_problem(std::span<const std::string_view> names,
                                         const double* parameters)
{
    for (std::size_t i = 0; i < names.size(); ++i) {
        if (!std::isfinite(parameters[i]))
            return fmt::format("{} = {} is not finite", names[i], parameters[i]);
    }
    return {};
}

void check_batch_sizes(const MaterialBatch& batch)
{
    const std::size_t n = batch.F.size();
    const auto check = [n](std::size_t size, const char* what) {
        if (size != 0 && size != n)
            fail("MaterialBatch: {} has {} entries for {} deformation gradients", what, size, n);
    };
    check(batch.psi.size(), "psi");
    check(batch.P.size(), "P");
    check(batch.d2psi_dF2.size(), "d2psi_dF2");
    if (n != 0 && batch.parameters == nullptr)
        fail("MaterialBatch: parameters is null for {} deformation gradients", n);
}

}  // namespace sinew::materials
