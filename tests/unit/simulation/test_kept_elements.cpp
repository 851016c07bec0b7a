// A model built to keep some elements' elastic energy only (Model's ChooseElements, what a
// rank of a distributed run does): two models keeping complementary sets, in shuffled orders,
// sum to the whole body's energy and gradient, and each kept element has the whole body's
// rest shape, material and parameters (its ψ, F and P are the whole model's for that element,
// its material, density and parameter fields too); the mass and the scales stay the whole
// body's, and every element is checked whichever a model keeps.

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <numeric>
#include <random>

#include <gtest/gtest.h>

#include <sinew/common/error.hpp>
#include <sinew/contact/contact_potential.hpp>
#include <sinew/energies/vertex_term.hpp>

#include "support/paths.hpp"
#include "support/scene_fixture.hpp"

namespace sinew::testing {
namespace {

// Two materials, one with a parameter field that varies per element, and Rayleigh damping
// (whose stiffness part the kept elements make).
const char* kTwoMaterialDampedBeam = R"~({
    "mesh": {"box": {"min": [0, 0, 0], "max": [0.4, 0.1, 0.1], "cells": [4, 2, 2]}},
    "materials": [
        {"model": "neo_hookean", "youngs_modulus": "1e5 * (1 + 3 * x / 0.4)", "poisson_ratio": 0.4},
        {"select": {"box": {"min": [0.2, -1, -1], "max": [1, 1, 1]}}, "model": "stvk",
         "youngs_modulus": 2e5, "poisson_ratio": 0.3}],
    "damping": {"mass": 0.5, "stiffness": 0.01}
})~";

// One process: its own contributions are the whole.
void add_this_process_part(const VecX& own, VecX& total) { total += own; }

// Keeps `elements`, summing with `sum`.
simulation::AcrossProcesses keeping(std::vector<int> elements, simulation::SumOverProcesses sum = add_this_process_part)
{
    simulation::AcrossProcesses processes;
    processes.choose_elements = [elements = std::move(elements), sum = std::move(sum)](const mesh::TetMesh&,
                                                                                        const fem::DofMap&) {
        simulation::KeptElements kept;
        kept.elements = elements;
        kept.sum = sum;
        return kept;
    };
    return processes;
}

struct ElementSplit {
    std::vector<int> first, second;  // complementary, each shuffled
};

ElementSplit split_every_third(int num_tets)
{
    ElementSplit s;
    for (int e = 0; e < num_tets; ++e) (e % 3 == 0 ? s.first : s.second).push_back(e);
    std::mt19937 random(7);
    std::shuffle(s.first.begin(), s.first.end(), random);
    std::shuffle(s.second.begin(), s.second.end(), random);
    return s;
}

VecX jittered_stretch(const simulation::Model& model)
{
    std::mt19937 random(3);
    std::uniform_real_distribution<double> jitter(-2e-3, 2e-3);
    VecX q = model.rest_positions();
    for (Eigen::Index i = 0; i < q.size(); ++i) q[i] += jitter(random) + 0.05 * q[i] * (i % 3 == 0);
    return q;
}

TEST(KeptElements, ComplementarySetsSumToTheWholeBodyElementByElement)
{
    const scene::Scene scene = scene_from_text(kTwoMaterialDampedBeam);
    const simulation::Simulation whole_simulation(scene);
    const simulation::Model& whole = whole_simulation.model();
    const int nt = whole.mesh().num_tets();
    ASSERT_GT(whole.elastic().num_blocks(), 1) << "both materials cover elements";
    const ElementSplit split = split_every_third(nt);
    // The choice is made on the scene's mesh and DOF map, once.
    int chosen = 0;
    simulation::AcrossProcesses first;
    first.choose_elements = [&](const mesh::TetMesh& mesh, const fem::DofMap& dofs) {
        ++chosen;
        EXPECT_EQ(mesh.num_tets(), nt);
        EXPECT_EQ(dofs.num_free(), whole.dofs().num_free());
        simulation::KeptElements kept;
        kept.elements = split.first;
        kept.sum = add_this_process_part;
        return kept;
    };
    simulation::Simulation a_simulation(scene, first);
    EXPECT_EQ(chosen, 1);
    simulation::Simulation b_simulation(scene, keeping(split.second));
    const simulation::Model& a = a_simulation.model();
    const simulation::Model& b = b_simulation.model();
    EXPECT_TRUE(whole.elastic_is_whole());
    EXPECT_FALSE(a.elastic_is_whole());
    EXPECT_EQ(a.elastic_elements(), split.first);
    EXPECT_EQ(static_cast<std::size_t>(a.elastic().rest_shape().volume.size()), split.first.size());

    const VecX q = jittered_stretch(whole);
    const double W = whole.elastic().value(q);
    EXPECT_NEAR(a.elastic().value(q) + b.elastic().value(q), W, 1e-12 * std::abs(W));
    VecX g_whole = VecX::Zero(q.size());
    VecX g_parts = VecX::Zero(q.size());
    whole.elastic().add_gradient(q, 1.0, g_whole);
    a.elastic().add_gradient(q, 1.0, g_parts);
    b.elastic().add_gradient(q, 1.0, g_parts);
    EXPECT_LT((g_parts - g_whole).cwiseAbs().maxCoeff(), 1e-10 * g_whole.cwiseAbs().maxCoeff());
    // Where the model needs the whole body's elastic forces it sums over the processes; here
    // a "sum" that adds the other model's part stands for the second process.
    simulation::Simulation c_simulation(scene, keeping(split.first, [&](const VecX& own, VecX& total) {
                                            total += own;
                                            b.elastic().add_gradient(q, 1.0, total);
                                        }));
    EXPECT_LT((c_simulation.model().whole_elastic_gradient(q) - g_whole).cwiseAbs().maxCoeff(),
              1e-10 * g_whole.cwiseAbs().maxCoeff());
    EXPECT_EQ(whole.whole_elastic_gradient(q), g_whole);
    // The mass and the scales of the stopping test are the whole body's on every process.
    EXPECT_EQ(a.mass().total(), whole.mass().total());
    EXPECT_EQ(a.mass().vertex_masses(), whole.mass().vertex_masses());
    EXPECT_EQ(a.system().stiffness_scale, whole.system().stiffness_scale);
    EXPECT_EQ(b.system().stiffness_scale, whole.system().stiffness_scale);
    EXPECT_EQ(a.system().density_scale, whole.system().density_scale);
    // The model's potential is then its part of the body's: the other terms come once per model.
    EXPECT_NEAR(a.potential().value(q) - a.elastic().value(q), whole.potential().value(q) - W, 1e-9 * std::abs(W));

    // Element k of a kept model is mesh element elastic_elements()[k], with its own material
    // and parameters (the field varies along x, so a mix-up of rows shows).
    const VecX psi_whole = whole.elastic().energy_densities(q);
    const std::vector<Mat3> P_whole = whole.elastic().stresses(q);
    const std::vector<Mat3> F_whole = whole.elastic().deformation_gradients(q);
    for (const simulation::Model* part : {&a, &b}) {
        const VecX psi = part->elastic().energy_densities(q);
        const std::vector<Mat3> P = part->elastic().stresses(q);
        const std::vector<Mat3> F = part->elastic().deformation_gradients(q);
        for (std::size_t k = 0; k < part->elastic_elements().size(); ++k) {
            const int e = part->elastic_elements()[k];
            EXPECT_EQ(psi[static_cast<Eigen::Index>(k)], psi_whole[e]) << "element " << e;
            EXPECT_EQ(P[k], P_whole[static_cast<std::size_t>(e)]) << "element " << e;
            EXPECT_EQ(F[k], F_whole[static_cast<std::size_t>(e)]) << "element " << e;
            EXPECT_EQ(part->elastic().material(part->elastic().block_of_element()[static_cast<Eigen::Index>(k)]).name(),
                      whole.elastic().material(whole.elastic().block_of_element()[e]).name());
            // The per-element output arrays went along, in the same order.
            const auto i = static_cast<Eigen::Index>(k);
            EXPECT_EQ(part->material_of_element()[i], whole.material_of_element()[e]);
            EXPECT_EQ(part->density()[i], whole.density()[e]);
            ASSERT_EQ(part->parameter_fields().size(), whole.parameter_fields().size());
            for (std::size_t f = 0; f < whole.parameter_fields().size(); ++f) {
                const double expected = whole.parameter_fields()[f].values[e];
                const double kept = part->parameter_fields()[f].values[i];
                EXPECT_TRUE(kept == expected || (std::isnan(kept) && std::isnan(expected)))
                    << whole.parameter_fields()[f].name << ", element " << e;
            }
        }
        EXPECT_EQ(part->density().size(), static_cast<Eigen::Index>(part->elastic_elements().size()));
    }
    // The damping is made on the kept energy, with the scene's coefficients.
    ASSERT_NE(a.damping(), nullptr);
    EXPECT_EQ(a.damping()->alpha(), 0.5);
    EXPECT_EQ(a.damping()->beta(), 0.01);
    EXPECT_EQ(a.system().damping, a.damping());
}

// A process's part of the body is its elements and the vertices it owns: a model whose elastic
// energy is a part while its vertex terms (gravity, nodal forces, springs) still count every
// vertex would sum those once per process where it needs the whole body's forces (the first
// contact's barrier stiffness), so it is refused.
TEST(KeptElements, TheTermsAreAllTheWholeBodysOrAllAProcesssPart)
{
    const scene::Scene scene = scene_from_text(kTwoMaterialDampedBeam);
    const simulation::Simulation whole_simulation(scene);
    EXPECT_TRUE(whole_simulation.model().terms_are_whole());
    simulation::Simulation kept_simulation(scene, keeping(split_every_third(whole_simulation.model().num_tets()).first));
    simulation::Model& kept = kept_simulation.model();
    EXPECT_THROW(static_cast<void>(kept.terms_are_whole()), Error);
    int vertex_terms = 0;
    for (const auto& term : kept.potential().terms())
        if (auto* vertex_term = dynamic_cast<energies::VertexTerm*>(term.get())) {
            EXPECT_THROW(static_cast<void>(kept.terms_are_whole()), Error) << "some vertex terms still whole";
            vertex_term->count_only({0, 1});
            ++vertex_terms;
        }
    EXPECT_GE(vertex_terms, 3) << "gravity, nodal forces and springs";
    EXPECT_FALSE(kept.terms_are_whole());
}

// Contact evaluated by each process on some surface vertices (a rank's own): the once-per-step
// queries (the smallest gap, the active pairs, which adapt the barrier stiffness and fill the
// stats) are each process's, combined over the processes into the whole body's.
TEST(KeptElements, AContactTermKeepingSomeVerticesCombinesItsStepMeasuresOverTheProcesses)
{
    const scene::Scene scene = scene_from_text(R"~({
        "mesh": {"box": {"min": [0, 0.0004, 0], "max": [0.2, 0.05, 0.1], "cells": [4, 1, 2]}},
        "materials": [{"model": "neo_hookean", "youngs_modulus": 1e5, "poisson_ratio": 0.4}],
        "contact": {"dhat": 0.005, "obstacles": [{"plane": {"point": [0, 0, 0], "normal": [0, 1, 0]}}]}
    })~");
    const simulation::Simulation whole_simulation(scene);
    const simulation::Model& whole = whole_simulation.model();
    VecX q = whole.rest_positions();
    for (Eigen::Index i = 1; i < q.size(); i += 3) q[i] -= 1e-5 * static_cast<double>(i % 7);  // unequal gaps
    const simulation::Model::ContactMeasures expected = whole.contact_measures(q);
    ASSERT_GT(expected.active_pairs, 2) << "the bottom face is within d̂";

    // Two processes, each keeping half the elements and every other surface vertex; each
    // combines its measures with the other's (found on the other's vertices alone).
    const ElementSplit split = split_every_third(whole.num_tets());
    std::array<simulation::Model*, 2> models{};
    const auto process = [&](int index, std::vector<int> elements) {
        simulation::AcrossProcesses processes;
        processes.choose_elements = [&, index, elements](const mesh::TetMesh&, const fem::DofMap&) {
            const auto other = [&models, index] { return models[static_cast<std::size_t>(1 - index)]->contact(); };
            simulation::KeptElements kept;
            kept.elements = elements;
            kept.sum = add_this_process_part;
            kept.min = [&q, other](double value) { return std::min(value, other()->min_distance(q)); };
            kept.total = [&q, other](double value) {
                return value + static_cast<double>(other()->active_pairs(q).size());
            };
            return kept;
        };
        return processes;
    };
    simulation::Simulation a_simulation(scene, process(0, split.first));
    simulation::Simulation b_simulation(scene, process(1, split.second));
    models = {&a_simulation.model(), &b_simulation.model()};
    const std::vector<int>& surface = whole.contact()->surface_vertices();
    for (int p = 0; p < 2; ++p) {
        std::vector<int> kept;
        for (std::size_t i = static_cast<std::size_t>(p); i < surface.size(); i += 2) kept.push_back(surface[i]);
        models[static_cast<std::size_t>(p)]->contact()->keep_terms_of(kept);
    }
    for (const simulation::Model* model : models) {
        const simulation::Model::ContactMeasures measures = model->contact_measures(q);
        EXPECT_EQ(measures.min_distance, expected.min_distance) << "the smallest of the processes' gaps, exactly";
        EXPECT_EQ(measures.active_pairs, expected.active_pairs);
        EXPECT_LT(static_cast<long>(model->contact()->active_pairs(q).size()), expected.active_pairs)
            << "each process finds its own vertices' pairs alone";
    }

    // Keeping some vertices without the processes to combine with is refused.
    simulation::Simulation lone(scene, keeping(split.first));
    lone.model().contact()->keep_terms_of({surface[0]});
    EXPECT_THROW(static_cast<void>(lone.model().contact_measures(q)), Error);
    const simulation::Simulation no_contact(scene_from_text(kTwoMaterialDampedBeam));
    EXPECT_THROW(static_cast<void>(no_contact.model().contact_measures(q)), Error);
}

// An obstacle that moves into the body during a step clears its path first (the feasible
// start): a model that keeps some elements moves the surface vertices of those alone, each
// as the whole model does (its solve reads no other, and a process of a distributed run
// holds no other).
TEST(KeptElements, TheFeasibleStartMovesTheKeptElementsSurfaceVerticesAsTheWholeModelDoes)
{
    const scene::Scene scene = scene_from_text(R"~({
        "mesh": {"box": {"min": [0, 0, 0], "max": [0.2, 0.05, 0.1], "cells": [4, 1, 2]}},
        "materials": [{"model": "neo_hookean", "youngs_modulus": 1e5, "poisson_ratio": 0.4}],
        "contact": {"dhat": 0.01, "obstacles": [{"box": {"min": [-0.1, 0.06, -0.1], "max": [0.3, 0.2, 0.2]},
            "keyframes": [{"time": 0, "translation": [0, 0, 0]}, {"time": 0.01, "translation": [0, -0.0105, 0]}]}]}
    })~");
    simulation::Simulation whole_simulation(scene);
    simulation::Model& whole = whole_simulation.model();
    const ElementSplit split = split_every_third(whole.num_tets());
    simulation::Simulation kept_simulation(scene, keeping(split.first));
    simulation::Model& kept = kept_simulation.model();
    const VecX& rest = whole.rest_positions();
    const time_integration::State start{rest, VecX::Zero(rest.size()), 0.0};
    whole.begin_step(start, 0.01);
    kept.begin_step(start, 0.01);
    VecX q_whole = rest, q_kept = rest;
    whole.make_feasible_start(q_whole);
    kept.make_feasible_start(q_kept);

    std::vector<bool> held(static_cast<std::size_t>(whole.mesh().num_vertices()), false);
    for (int e : split.first)
        for (int a = 0; a < 4; ++a) held[static_cast<std::size_t>(whole.mesh().T(e, a))] = true;
    int moved_held = 0, moved_elsewhere = 0;
    for (int v = 0; v < whole.mesh().num_vertices(); ++v) {
        const Vec3 moved = q_whole.segment<3>(3 * v);
        const bool moves = moved != rest.segment<3>(3 * v);
        const bool is_held = held[static_cast<std::size_t>(v)];
        (is_held ? moved_held : moved_elsewhere) += moves;
        EXPECT_EQ(Vec3(q_kept.segment<3>(3 * v)), is_held ? moved : Vec3(rest.segment<3>(3 * v))) << "vertex " << v;
    }
    EXPECT_GT(moved_held, 0) << "the box must reach kept elements' vertices";
    EXPECT_GT(moved_elsewhere, 0) << "and others'";
}

TEST(KeptElements, ElementsOutOfRangeOrRepeatedAreRefused)
{
    const scene::Scene scene = scene_from_text(kTwoMaterialDampedBeam);
    const int nt = simulation::Simulation(scene).model().mesh().num_tets();
    EXPECT_THROW(simulation::Simulation(scene, keeping({0, nt})), Error);
    EXPECT_THROW(simulation::Simulation(scene, keeping({-1})), Error);
    EXPECT_THROW(simulation::Simulation(scene, keeping({3, 1, 3})), Error);
    EXPECT_THROW(simulation::Simulation(scene, keeping({1, 2}, nullptr)), Error);
    // Its frames and diagnoses need the processes' exchange, which a lone model lacks.
    scene::Scene writing = scene;
    writing.output.directory = temp_dir("kept_elements_without_exchange");
    simulation::Simulation lone(writing, keeping({0}));
    EXPECT_THROW(simulation::diagnose_elements(lone.model(), lone.model().rest_positions()), Error);
    simulation::RunOptions no_steps;
    no_steps.max_steps = 0;
    EXPECT_THROW(lone.run(no_steps), Error);
}

// The mesh comes through share_mesh when the processes share it (rank 0 reads it for all):
// the model loads it only through that, once, and builds itself on what it returns.
TEST(KeptElements, AModelBuiltAcrossProcessesTakesTheMeshItsShareReturns)
{
    const scene::Scene scene = scene_from_text(kTwoMaterialDampedBeam);
    int loads = 0;
    simulation::AcrossProcesses processes;
    processes.share_mesh = [&](const std::function<mesh::TetMesh()>& load) {
        ++loads;
        mesh::TetMesh mesh = load();
        mesh.X.col(0) *= 2;  // what another process's copy might hold
        return mesh;
    };
    const simulation::Simulation simulation(scene, processes);
    EXPECT_EQ(loads, 1);
    EXPECT_DOUBLE_EQ(simulation.model().mesh().X.col(0).maxCoeff(), 0.8);
    EXPECT_DOUBLE_EQ(simulation.model().rest_positions().maxCoeff(), 0.8);
    EXPECT_TRUE(simulation.model().elastic_is_whole()) << "sharing the mesh keeps every element";
}

// A process that writes nothing of the whole mesh (a distributed run's rank other than the
// first) keeps the mesh's tets, region tags and cell arrays of its kept elements alone, in
// their order, while the model still counts the body's; a model of every element has none to
// drop.
TEST(KeptElements, TheMeshCanKeepTheKeptElementsAlone)
{
    const scene::Scene scene = scene_from_text(kTwoMaterialDampedBeam);
    const auto tagged = [](const std::function<mesh::TetMesh()>& load) {
        mesh::TetMesh mesh = load();
        for (int e = 0; e < mesh.num_tets(); ++e) mesh.region[e] = 10 + e % 7;
        mesh.cell_data["stiffness_map"] = VecX::LinSpaced(mesh.num_tets(), 1, 2);
        return mesh;
    };
    simulation::AcrossProcesses whole_processes;
    whole_processes.share_mesh = tagged;
    const simulation::Simulation whole_simulation(scene, whole_processes);
    const mesh::TetMesh& whole = whole_simulation.model().mesh();
    const ElementSplit split = split_every_third(whole.num_tets());

    simulation::AcrossProcesses processes = keeping(split.second);
    processes.share_mesh = tagged;
    simulation::Simulation simulation(scene, processes);
    simulation::Model& model = simulation.model();
    EXPECT_TRUE(model.mesh_is_whole());
    const VecX q = jittered_stretch(model);
    const double energy = model.elastic().value(q);
    model.keep_mesh_elements_of_elastic();
    EXPECT_FALSE(model.mesh_is_whole());
    EXPECT_EQ(model.num_tets(), whole.num_tets());
    const mesh::TetMesh& kept = model.mesh();
    ASSERT_EQ(kept.num_tets(), static_cast<int>(split.second.size()));
    ASSERT_EQ(kept.region.size(), kept.num_tets());
    for (int k = 0; k < kept.num_tets(); ++k) {
        const int e = split.second[static_cast<std::size_t>(k)];
        EXPECT_EQ(kept.T.row(k), whole.T.row(e)) << "row " << k;
        EXPECT_EQ(kept.region[k], whole.region[e]) << "row " << k;
        EXPECT_EQ(kept.cell_data.at("stiffness_map")[k], whole.cell_data.at("stiffness_map")[e]) << "row " << k;
    }
    EXPECT_TRUE(kept.X == whole.X) << "every vertex stays";
    EXPECT_EQ(model.elastic().value(q), energy) << "the elastic energy has its own elements";
    model.keep_mesh_elements_of_elastic();  // again: nothing more to drop
    EXPECT_EQ(model.mesh().num_tets(), static_cast<int>(split.second.size()));

    simulation::Simulation every_element(scene);
    EXPECT_THROW(every_element.model().keep_mesh_elements_of_elastic(), Error);
}

// Every element is evaluated and checked, kept or not: the ranks of a distributed run refuse
// the same scene with the same message, none left waiting for the others.
TEST(KeptElements, AnImpossibleParameterOnElementsKeptElsewhereIsStillRefused)
{
    const scene::Scene scene = scene_from_text(R"~({
        "mesh": {"box": {"min": [0, 0, 0], "max": [0.4, 0.1, 0.1], "cells": [4, 2, 2]}},
        "materials": [{"model": "neo_hookean", "youngs_modulus": "1e5 * (x - 0.1)", "poisson_ratio": 0.4}]
    })~");
    // Keep the elements where E > 0 only.
    const mesh::TetMesh box = simulation::Simulation(scene_from_text(kTwoMaterialDampedBeam)).model().mesh();
    std::vector<int> positive;
    for (int e = 0; e < box.num_tets(); ++e) {
        double x = 0;
        for (int a = 0; a < 4; ++a) x += box.X(box.T(e, a), 0) / 4;
        if (x > 0.2) positive.push_back(e);
    }
    ASSERT_FALSE(positive.empty());
    try {
        simulation::Simulation kept(scene, keeping(positive));
        FAIL() << "a negative Young's modulus on elements the model does not keep was accepted";
    } catch (const SceneError& error) {
        EXPECT_EQ(error.json_path(), "/materials/0");
    }
}

}  // namespace
}  // namespace sinew::testing
