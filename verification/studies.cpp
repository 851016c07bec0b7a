#include "studies.hpp"

#include <cmath>

#include <fmt/format.h>

#include <sinew/scene/json_reader.hpp>
#include <sinew/scene/load_scene.hpp>

namespace sinew::verification {

std::unique_ptr<simulation::Simulation> simulation_from_text(const std::string& json_text)
{
    return std::make_unique<simulation::Simulation>(
        scene::scene_from_json(scene::parse_json(json_text, "<verification scene>")));
}

std::unique_ptr<simulation::Simulation> spring_oscillator(const std::string& integrator, double omega, double h,
                                                          double duration, double amplitude)
{
    const double k = 0.25 * omega * omega;  // the corner vertex's lumped mass is ρV/4 = 0.25 kg
    auto sim = simulation_from_text(fmt::format(R"({{
      "mesh": {{"box": {{"max": [0.1, 0.1, 0.1], "cells": [1, 1, 1]}}}},
      "materials": [{{"model": "linear", "youngs_modulus": 1e-9, "poisson_ratio": 0.3, "density": 1000}}],
      "fixed": [{{"select": {{"indices": [0, 1, 2, 3, 4, 5, 6]}}}}],
      "loads": {{"gravity": [0, 0, 0],
                "springs": [{{"select": {{"indices": [7]}}, "target": [0, 0, 0], "relative": true, "stiffness": {}}}]}},
      "time": {{"integrator": "{}", "dt": {}, "duration": {}, "max_splits": 0}},
      "solver": {{"tolerance": 1e-14}}
    }})", k, integrator, h, duration));
    sim->state().q[21] += amplitude;
    return sim;
}

std::vector<double> oscillator_errors(const std::string& integrator, double omega, double duration,
                                      const std::vector<double>& steps)
{
    std::vector<double> errors;
    const double A = 0.01;
    for (double h : steps) {
        auto sim = spring_oscillator(integrator, omega, h, duration, A);
        const int n = static_cast<int>(std::llround(duration / h));
        for (int i = 0; i < n; ++i) sim->step();
        const double dx = sim->state().q[21] - sim->model().rest_positions()[21] - A * std::cos(omega * duration);
        const double dv = sim->state().v[21] + A * omega * std::sin(omega * duration);
        errors.push_back(std::sqrt(dx * dx + dv * dv / (omega * omega)));
    }
    return errors;
}

std::vector<VecX> beam_positions(const std::string& integrator, double duration, const std::vector<double>& steps)
{
    std::vector<VecX> result;
    for (double h : steps) {
        auto sim = simulation_from_text(fmt::format(R"({{
          "mesh": {{"box": {{"max": [1, 0.1, 0.1], "cells": [8, 1, 1]}}}},
          "materials": [{{"model": "neo_hookean", "youngs_modulus": 1e5, "poisson_ratio": 0.3, "density": 1000}}],
          "fixed": [{{"select": {{"side": "x_min"}}}}],
          "time": {{"integrator": "{}", "dt": {}, "duration": {}, "max_splits": 0}},
          "solver": {{"tolerance": 1e-13}}
        }})", integrator, h, duration));
        const int n = static_cast<int>(std::llround(duration / h));
        for (int i = 0; i < n; ++i) sim->step();
        result.push_back(sim->state().q);
    }
    return result;
}

std::vector<double> observed_orders(const std::vector<double>& errors)
{
    std::vector<double> orders;
    for (std::size_t i = 0; i + 1 < errors.size(); ++i) orders.push_back(std::log2(errors[i] / errors[i + 1]));
    return orders;
}

std::vector<double> successive_differences(const std::vector<VecX>& solutions)
{
    std::vector<double> differences;
    for (std::size_t i = 0; i + 1 < solutions.size(); ++i)
        differences.push_back((solutions[i] - solutions[i + 1]).norm() / std::sqrt(double(solutions[i].size())));
    return differences;
}

std::vector<double> linear_body_energy(const std::string& integrator, double h, int steps)
{
    auto sim = simulation_from_text(fmt::format(R"({{
      "mesh": {{"box": {{"max": [0.4, 0.1, 0.1], "cells": [4, 1, 1]}}}},
      "materials": [{{"model": "linear", "youngs_modulus": 1e5, "poisson_ratio": 0.3, "density": 1000}}],
      "fixed": [{{"select": {{"side": "x_min"}}}}],
      "loads": {{"gravity": [0, 0, 0]}},
      "time": {{"integrator": "{}", "dt": {}, "duration": {}, "max_splits": 0}},
      "solver": {{"tolerance": 1e-14}}
    }})", integrator, h, h * steps));
    VecX& q = sim->state().q;
    const VecX& X = sim->model().rest_positions();
    for (int v = 0; v < q.size() / 3; ++v)
        if (X[3 * v] > 1e-9) q[3 * v + 1] += 0.05 * X[3 * v];  // shear the free part
    auto total = [&] { return sim->model().mass().kinetic_energy(sim->state().v) + sim->model().potential().value(q); };
    std::vector<double> energy{total()};
    for (int i = 0; i < steps; ++i) {
        if (sim->step().status == time_integration::StepStatus::DIVERGED) break;
        energy.push_back(total());
    }
    return energy;
}

namespace {

/// ∫ over a tet of λ^α (a monomial of barycentric coordinates): 6V α!/(|α| + 3)!.
double barycentric_monomial_integral(const std::array<int, 4>& alpha, double volume)
{
    auto factorial = [](int n) {
        double f = 1;
        for (int i = 2; i <= n; ++i) f *= i;
        return f;
    };
    double numerator = 1;
    int degree = 0;
    for (int a : alpha) {
        numerator *= factorial(a);
        degree += a;
    }
    return 6 * volume * numerator / factorial(degree + 3);
}

}  // namespace

BarErrors hanging_bar(int cells_along)
{
    const double L = 1.0, E = 1e6, rho = 1000, g = 9.81, side = 0.1;
    const int across = std::max(1, cells_along / 8);
    auto sim = simulation_from_text(fmt::format(R"({{
      "mesh": {{"box": {{"max": [{side}, {side}, {L}], "cells": [{across}, {across}, {n}]}}}},
      "materials": [{{"model": "linear", "youngs_modulus": {E}, "poisson_ratio": 0, "density": {rho}}}],
      "fixed": [{{"select": {{"side": "z_max"}}, "axes": "z"}},
                {{"select": {{"side": "x_min"}}, "axes": "x"}},
                {{"select": {{"side": "y_min"}}, "axes": "y"}}],
      "loads": {{"gravity": [0, 0, {minus_g}]}},
      "time": {{"integrator": "quasi_static", "dt": 1, "duration": 1}},
      "solver": {{"tolerance": 1e-13}}
    }})", fmt::arg("side", side), fmt::arg("L", L), fmt::arg("across", across), fmt::arg("n", cells_along),
          fmt::arg("E", E), fmt::arg("rho", rho), fmt::arg("minus_g", -g)));
    sim->step();
    const auto& mesh = sim->model().mesh();
    const VecX u_h = sim->state().q - sim->model().rest_positions();
    const double c = rho * g / (2 * E);  // u_z = c (z² − L²), ∂u_z/∂z = 2cz
    double error2 = 0, norm2 = 0, gradient_error2 = 0, gradient_norm2 = 0;
    const auto& rest = sim->model().elastic().rest_shape();
    const std::vector<Mat3> deformation = sim->model().elastic().deformation_gradients(sim->state().q);
    // ∫ (Σ aᵢλᵢ)² over a tet of volume W: W/20 Σᵢⱼ aᵢaⱼ(1 + δᵢⱼ).
    auto linear_square = [](const std::array<double, 4>& a, double W) {
        double sum = 0;
        for (int i = 0; i < 4; ++i)
            for (int j = 0; j < 4; ++j) sum += a[i] * a[j] * (1 + (i == j));
        return W * sum / 20;
    };
    for (int e = 0; e < mesh.num_tets(); ++e) {
        const double W = rest.volume[e];
        std::array<double, 4> z{}, uh_z{};
        std::array<Vec3, 4> uh{};
        for (int a = 0; a < 4; ++a) {
            const int v = mesh.T(e, a);
            z[a] = mesh.X(v, 2);
            uh[a] = u_h.segment<3>(3 * v);
            uh_z[a] = uh[a].z();
        }
        // Exact u_z as a homogeneous quadratic in the barycentric coordinates λ:
        // c((Σ zᵢλᵢ)² − L²(Σλᵢ)²); the P1 solution is Σ uᵢλᵢ = Σ uᵢλᵢ Σλⱼ. Their difference
        // e = Σᵢⱼ Cᵢⱼ λᵢλⱼ is integrated squared with the monomial formula.
        Eigen::Matrix4d C, U;
        for (int i = 0; i < 4; ++i)
            for (int j = 0; j < 4; ++j) {
                U(i, j) = c * (z[i] * z[j] - L * L);
                C(i, j) = 0.5 * (uh_z[i] + uh_z[j]) - U(i, j);
            }
        auto integral_of_square = [&](const Eigen::Matrix4d& M) {
            double sum = 0;
            for (int i = 0; i < 4; ++i)
                for (int j = 0; j < 4; ++j)
                    for (int k = 0; k < 4; ++k)
                        for (int l = 0; l < 4; ++l) {
                            std::array<int, 4> alpha{0, 0, 0, 0};
                            ++alpha[i];
                            ++alpha[j];
                            ++alpha[k];
                            ++alpha[l];
                            sum += M(i, j) * M(k, l) * barycentric_monomial_integral(alpha, W);
                        }
            return sum;
        };
        error2 += integral_of_square(C);
        norm2 += integral_of_square(U);
        // The exact lateral displacements are zero (ν = 0).
        std::array<double, 4> ux{}, uy{};
        for (int a = 0; a < 4; ++a) {
            ux[a] = uh[a].x();
            uy[a] = uh[a].y();
        }
        error2 += linear_square(ux, W) + linear_square(uy, W);
        // Gradients: the P1 gradient is constant; the exact one is (0, 0, 2cz), z linear in λ.
        const Mat3 grad_h = deformation[static_cast<std::size_t>(e)] - Mat3::Identity();  // ∇u_h
        Mat3 other = grad_h;
        other(2, 2) = 0;
        gradient_error2 += W * other.squaredNorm();
        // ∫ (G − 2cz)² with z = Σ zᵢλᵢ: W(G² − 2G·2c z̄ + 4c² ∫z²/W), ∫λᵢλⱼ = W(1 + δᵢⱼ)/20.
        const double G = grad_h(2, 2);
        double z_mean = 0, z2 = 0;
        for (int i = 0; i < 4; ++i) {
            z_mean += z[i] / 4;
            for (int j = 0; j < 4; ++j) z2 += z[i] * z[j] * (1 + (i == j)) / 20;
        }
        gradient_error2 += W * (G * G - 4 * c * G * z_mean + 4 * c * c * z2);
        gradient_norm2 += W * 4 * c * c * z2;
    }
    return {L / cells_along, mesh.num_tets(), std::sqrt(error2 / norm2), std::sqrt(gradient_error2 / gradient_norm2)};
}

CantileverResult cantilever_deflection(int cells_along, int cells_across)
{
    const double L = 1, b = 0.1, E = 1e6, nu = 0.3, rho = 1000, g = 0.01;
    auto sim = simulation_from_text(fmt::format(R"({{
      "mesh": {{"box": {{"max": [{L}, {b}, {b}], "cells": [{n}, {m}, {m}]}}}},
      "materials": [{{"model": "linear", "youngs_modulus": {E}, "poisson_ratio": {nu}, "density": {rho}}}],
      "fixed": [{{"select": {{"side": "x_min"}}}}],
      "loads": {{"gravity": [0, {minus_g}, 0]}},
      "time": {{"integrator": "quasi_static", "dt": 1, "duration": 1}},
      "solver": {{"tolerance": 1e-13}}
    }})", fmt::arg("L", L), fmt::arg("b", b), fmt::arg("n", cells_along), fmt::arg("m", cells_across),
          fmt::arg("E", E), fmt::arg("nu", nu), fmt::arg("rho", rho), fmt::arg("minus_g", -g)));
    sim->step();
    const auto& X = sim->model().mesh().X;
    double tip = 0;
    int count = 0;
    for (int v = 0; v < X.rows(); ++v)
        if (X(v, 0) > L - 1e-9) {
            tip += sim->state().q[3 * v + 1] - X(v, 1);
            ++count;
        }
    tip /= count;
    const double q = rho * g * b * b, I = b * b * b * b / 12, A = b * b, G = E / (2 * (1 + nu));
    const double eb = q * L * L * L * L / (8 * E * I);
    const double timoshenko = eb + q * L * L / (2 * (5.0 / 6.0) * G * A);
    return {cells_along, cells_across, sim->model().mesh().num_tets(), -tip, eb, timoshenko};
}

}  // namespace sinew::verification
