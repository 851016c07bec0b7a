// sinew_verify: runs the verification studies and writes their numbers as JSON, for
// verification/make_report.py (see verification/run.sh).
//
//     sinew_verify OUTPUT.json [--quick]

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include <nlohmann/json.hpp>

#include <sinew/common/atomic_file.hpp>
#include <sinew/common/error.hpp>

#include "studies.hpp"

namespace {

using nlohmann::json;
using namespace sinew::verification;

const std::vector<std::pair<std::string, int>> SCHEMES = {{"backward_euler", 1},
                                                           {"bdf2", 2},
                                                           {"newmark", 2},
                                                           {"implicit_midpoint", 2},
                                                           {"symplectic_euler", 1}};

json temporal_study(bool quick)
{
    json out;
    const double omega = 2 * std::numbers::pi;
    std::vector<double> steps;
    for (int k = 0; k < (quick ? 4 : 6); ++k) steps.push_back(1.0 / (40 << k));
    json oscillator = {{"omega", omega}, {"duration", 1.125}, {"steps", steps}, {"schemes", json::object()}};
    for (const auto& [name, order] : SCHEMES) {
        const auto errors = oscillator_errors(name, omega, 1.125, steps);
        oscillator["schemes"][name] = {{"theory", order}, {"errors", errors}, {"orders", observed_orders(errors)}};
        std::fprintf(stderr, "oscillator %s done\n", name.c_str());
    }
    out["oscillator"] = oscillator;

    std::vector<double> beam_steps;
    for (int k = 0; k < (quick ? 4 : 5); ++k) beam_steps.push_back(0.02 / (1 << k));
    json beam = {{"duration", 0.2}, {"steps", beam_steps}, {"schemes", json::object()}};
    for (const auto& [name, order] : SCHEMES) {
        if (name == "symplectic_euler") continue;  // explicit: unstable at these steps on this beam
        const auto differences = successive_differences(beam_positions(name, 0.2, beam_steps));
        beam["schemes"][name] = {{"theory", order}, {"differences", differences},
                                 {"orders", observed_orders(differences)}};
        std::fprintf(stderr, "beam %s done\n", name.c_str());
    }
    out["beam"] = beam;
    return out;
}

json energy_study(bool quick)
{
    const double h = 0.005;
    const int steps = quick ? 200 : 2000;
    json out = {{"dt", h}, {"steps", steps}, {"schemes", json::object()}};
    for (const auto& [name, order] : SCHEMES) {
        const auto energy = linear_body_energy(name, h, steps);
        double drift = 0;
        for (double e : energy) drift = std::max(drift, std::abs(e / energy.front() - 1));
        out["schemes"][name] = {{"energy", energy}, {"max_relative_drift", drift},
                                {"final_ratio", energy.back() / energy.front()}};
        std::fprintf(stderr, "energy %s done\n", name.c_str());
    }
    return out;
}

json spatial_study(bool quick)
{
    json rows = json::array();
    for (int n : quick ? std::vector<int>{4, 8, 16} : std::vector<int>{4, 8, 16, 32, 64}) {
        const BarErrors e = hanging_bar(n);
        rows.push_back({{"cells_along", n}, {"h", e.h}, {"tets", e.tets}, {"l2_error", e.l2_error},
                        {"gradient_error", e.gradient_error}});
        std::fprintf(stderr, "bar %d done\n", n);
    }
    return rows;
}

json cantilever_study(bool quick)
{
    json rows = json::array();
    const std::vector<std::pair<int, int>> meshes =
        quick ? std::vector<std::pair<int, int>>{{10, 1}, {20, 2}, {40, 4}}
              : std::vector<std::pair<int, int>>{{10, 1}, {20, 2}, {40, 4}, {80, 8}};
    for (const auto& [along, across] : meshes) {
        const CantileverResult r = cantilever_deflection(along, across);
        rows.push_back({{"cells_along", along}, {"cells_across", across}, {"tets", r.tets},
                        {"tip_deflection", r.tip_deflection}, {"euler_bernoulli", r.euler_bernoulli},
                        {"timoshenko", r.timoshenko}});
        std::fprintf(stderr, "cantilever %dx%d done\n", along, across);
    }
    return rows;
}

}  // namespace

int main(int argc, char** argv)
{
    if (argc < 2) {
        std::fprintf(stderr, "usage: sinew_verify OUTPUT.json [--quick]\n");
        return 2;
    }
    const bool quick = argc > 2 && std::string(argv[2]) == "--quick";
    try {
        json report = {{"quick", quick},
                       {"temporal", temporal_study(quick)},
                       {"energy", energy_study(quick)},
                       {"spatial", spatial_study(quick)},
                       {"cantilever", cantilever_study(quick)}};
        sinew::write_file_atomically(argv[1], report.dump(1) + "\n");
    } catch (const sinew::Error& e) {
        std::fprintf(stderr, "error: %s\n", e.what());
        return 1;
    }
    return 0;
}
