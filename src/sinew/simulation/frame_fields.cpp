#include <sinew/simulation/frame_fields.hpp>

#include <Eigen/LU>

#include <cmath>

namespace sinew::simulation {

void add_stress_fields(const std::vector<Mat3>& F, const std::vector<Mat3>& P, std::vector<output::Field>& cell_fields)
{
    const std::size_t nt = F.size();
    output::Field cauchy{"cauchy_stress", 9, std::vector<double>(9 * nt)};
    output::Field von_mises{"von_mises", 1, std::vector<double>(nt)};
    output::Field strain{"green_strain", 9, std::vector<double>(9 * nt)};
    for (std::size_t e = 0; e < nt; ++e) {
        const double J = F[e].determinant();
        // An inverted tet has no physical Cauchy stress; NaN says so instead of a wrong number.
        const Mat3 sigma = J > 0 ? Mat3(P[e] * F[e].transpose() / J) : Mat3::Constant(std::nan(""));
        const Mat3 s = sigma - sigma.trace() / 3 * Mat3::Identity();
        von_mises.values[e] = std::sqrt(1.5 * s.squaredNorm());
        const Mat3 E = 0.5 * (F[e].transpose() * F[e] - Mat3::Identity());
        // Row-major, as VTK reads a 9-component tensor (ParaView's "Tensor" arrays).
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) {
                cauchy.values[9 * e + 3 * i + j] = sigma(i, j);
                strain.values[9 * e + 3 * i + j] = E(i, j);
            }
    }
    cell_fields.push_back(std::move(cauchy));
    cell_fields.push_back(std::move(von_mises));
    cell_fields.push_back(std::move(strain));
}

output::Field elastic_force_field(const VecX& elastic_gradient)
{
    output::Field force{"elastic_force", 3, std::vector<double>(static_cast<std::size_t>(elastic_gradient.size()))};
    for (Eigen::Index i = 0; i < elastic_gradient.size(); ++i)
        force.values[static_cast<std::size_t>(i)] = -elastic_gradient[i];
    return force;
}

void add_parameter_fields(const Model& model, std::vector<output::Field>& cell_fields)
{
    const auto as_field = [](const std::string& name, const VecX& values) {
        return output::Field{name, 1, std::vector<double>(values.data(), values.data() + values.size())};
    };
    for (const ParameterField& field : model.parameter_fields()) cell_fields.push_back(as_field(field.name, field.values));
    cell_fields.push_back(as_field("density", model.density()));
}

}  // namespace sinew::simulation
