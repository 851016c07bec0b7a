// sinew::time_integration for Python: the objectives of implicit steps (IncrementalPotential,
// StaticPotential) with value, gradient and Hessian, the mass matrix, and the integrators' names.

#include <sinew/time_integration/implicit_solve.hpp>
#include <sinew/time_integration/incremental_potential.hpp>
#include <sinew/time_integration/static_potential.hpp>
#include <sinew/time_integration/time_integrator.hpp>

#include <fmt/format.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "handles.hpp"

namespace sinew::python {
namespace {

using time_integration::IncrementalPotential;
using time_integration::StaticPotential;

/// An objective with the vectors it refers to, owned here, and the simulation it reads (kept
/// alive, so the objective outlives a rebuild of its Simulation and the Simulation itself).
template <typename Objective>
struct ObjectiveHandle {
    std::shared_ptr<simulation::Simulation> simulation;
    VecX q0;
    VecX v_tilde;
    VecX q_target;
    time_integration::MassEntries mass_entries;
    double c = 1;
    double w = 1;
    std::unique_ptr<Objective> objective;
    optimization::SparseMatrix H;

    const time_integration::MechanicalSystem& system() const
    {
        return simulation->model().system();
    }
    int n() const { return objective->num_variables(); }

    VecX variables(const py::handle& a, const char* what) const
    {
        const DoubleArray array = DoubleArray::ensure(a);
        if (!array || array.ndim() != 1 || array.size() != n()) {
            PyErr_Clear();
            value_error(fmt::format("{}: expected a 1-D array of the {} free DOFs (num_variables)",
                                    what, n()));
        }
        return Eigen::Map<const VecX>(array.data(), array.size());
    }
};

using IncrementalHandle = ObjectiveHandle<IncrementalPotential>;
using StaticHandle = ObjectiveHandle<StaticPotential>;

VecX dofs_or(const py::handle& a, const VecX& fallback, const char* what)
{
    return a.is_none() ? fallback : to_dofs(a, fallback.size() / 3, what);
}

std::unique_ptr<IncrementalHandle> make_incremental(SimulationHandle& h, const py::handle& q0,
                                                    const py::handle& v_tilde,
                                                    std::optional<double> c, double w,
                                                    const py::handle& q_target)
{
    auto handle = std::make_unique<IncrementalHandle>();
    handle->simulation = h.shared();
    simulation::Simulation& sim = *handle->simulation;
    handle->q0 = dofs_or(q0, h.q(), "q0");
    handle->v_tilde = dofs_or(v_tilde, h.v(), "v_tilde");
    handle->c = c.value_or(sim.scene().time.dt);
    handle->w = w;
    if (!(handle->c > 0) || !std::isfinite(handle->c))
        value_error(fmt::format("c must be positive, got {}", handle->c));
    if (!(handle->w > 0) || !std::isfinite(handle->w))
        value_error(fmt::format("w must be positive, got {}", handle->w));
    if (q_target.is_none()) {
        // As BackwardEuler::step: the fixed DOFs at their positions of the step's end.
        handle->q_target = handle->q0;
        sim.model().prescribe(sim.state().t + handle->c, handle->q_target);
    } else {
        handle->q_target = to_dofs(q_target, h.q().size() / 3, "q_target");
    }
    handle->mass_entries = time_integration::mass_hessian_entries(handle->system());
    handle->objective = std::make_unique<IncrementalPotential>(
        handle->system(), handle->q0, handle->v_tilde, handle->c, handle->w, handle->q_target,
        handle->mass_entries);
    return handle;
}

std::unique_ptr<StaticHandle> make_static(SimulationHandle& h, const py::handle& q_fixed)
{
    auto handle = std::make_unique<StaticHandle>();
    handle->simulation = h.shared();
    handle->q0 = dofs_or(q_fixed, h.q(), "q_fixed");
    handle->objective = std::make_unique<StaticPotential>(handle->system(), handle->q0);
    return handle;
}

/// The methods both objectives share.
template <typename Handle>
void bind_objective_methods(py::class_<Handle>& cls)
{
    cls.def_property_readonly("num_variables", &Handle::n,
                              "k, the number of free DOFs (the unknowns).")
        .def(
            "value",
            [](Handle& h, const py::handle& x) { return h.objective->value(h.variables(x, "x")); },
            py::arg("x"),
            "The objective's value at x (k,); +inf where an element of a model that forbids\n"
            "inversion is inverted.")
        .def(
            "gradient",
            [](Handle& h, const py::handle& x) {
                VecX g;
                h.objective->gradient(h.variables(x, "x"), g);
                return vector_copy(g);
            },
            py::arg("x"), "The gradient (k,) at x (k,).")
        .def(
            "hessian",
            [](Handle& h, const py::handle& x, bool projected, bool full) {
                const VecX at = h.variables(x, "x");
                VecX g;
                if (projected) {
                    if (!h.objective->convexified_hessian(at, h.H))
                        value_error(
                            "this simulation's scene has no PSD projection to apply "
                            "(solver.psd_projection 'none' or project_on_demand false)");
                } else {
                    h.objective->gradient_hessian(at, g, h.H);
                }
                return sparse_matrix(h.H, full);
            },
            py::arg("x"), py::arg("projected") = false, py::arg("full") = true,
            "The Hessian (k x k) at x (k,).\n\n"
            "Args:\n"
            "    x: the free variables.\n"
            "    projected: False gives the Hessian Newton's method tries first (exact with the\n"
            "        default solver.project_on_demand); True the convexified one (each element's\n"
            "        d2psi_dF2 projected as solver.psd_projection says).\n"
            "    full: True gives the full symmetric matrix, False its upper triangle (as "
            "stored).\n\n"
            "Returns:\n"
            "    scipy.sparse.csc_matrix; without SciPy, the CSC arrays (data, indices, indptr).")
        .def(
            "stopping_measure",
            [](Handle& h, const py::handle& x, const py::handle& g) {
                const VecX at = h.variables(x, "x");
                VecX gradient;
                if (g.is_none())
                    h.objective->gradient(at, gradient);
                else
                    gradient = h.variables(g, "g");
                return h.objective->stopping_measure(at, gradient);
            },
            py::arg("x"), py::arg("g") = py::none(),
            "The dimensionless residual r(g) of the stopping test (docs/solver.md); g defaults to\n"
            "the gradient at x.")
        .def(
            "max_step_size",
            [](Handle& h, const py::handle& x, const py::handle& dx) {
                return h.objective->max_step_size(h.variables(x, "x"), h.variables(dx, "dx"));
            },
            py::arg("x"), py::arg("dx"),
            "Largest alpha <= 1 keeping x + alpha dx admissible (1 without barriers).")
        .def(
            "value_scale",
            [](Handle& h, const py::handle& x) {
                const VecX at = h.variables(x, "x");
                return h.objective->value_scale(at, h.objective->value(at));
            },
            py::arg("x"),
            "The magnitude round-off is judged against: the sum of the terms' magnitudes.");
}

}  // namespace

void bind_time_integration(py::module_& m)
{
    m.def(
        "available_integrators", &time_integration::available_integrators,
        "Names of the time integrators, the values of a scene's time.integrator: backward_euler,\n"
        "bdf2, newmark, implicit_midpoint, quasi_static, forward_euler, symplectic_euler.");

    py::class_<IncrementalHandle> incremental(
        m, "IncrementalPotential",
        "The objective of an implicit step in velocity form (C++\n"
        "sinew::time_integration::IncrementalPotential), over the free velocities v (k,):\n\n"
        "    E(v) = 1/2 (v - v_tilde)^T M (v - v_tilde) + w V(q0 + c v)\n"
        "    grad E = M (v - v_tilde) + w c grad V,   hess E = M + w c^2 hess V\n\n"
        "With the defaults it is Backward Euler's at the simulation's current state:\n"
        "(q0, v_tilde, c, w) = (q, v, dt, 1), fixed DOFs at their positions of t + dt.\n"
        "It copies the vectors it needs and keeps the model alive, so it stays valid while\n"
        "the simulation steps on.\n\n"
        "Example:\n"
        "    E = sim.incremental_potential()\n"
        "    v = E.initial_guess()\n"
        "    E.value(v), E.gradient(v), E.hessian(v)     # float, (k,), scipy.sparse (k, k)");
    incremental
        .def(
            py::init(&make_incremental), py::arg("simulation"), py::arg("q0") = py::none(),
            py::arg("v_tilde") = py::none(), py::arg("c") = py::none(), py::arg("w") = 1.0,
            py::arg("q_target") = py::none(),
            "Args:\n"
            "    simulation: the Simulation whose model (mass, potential, fixed DOFs) it uses.\n"
            "    q0: (n, 3) base positions; None: the current q.\n"
            "    v_tilde: (n, 3) predicted velocities; None: the current v.\n"
            "    c: dx/dv (s), > 0; None: dt.\n"
            "    w: weight of the potential, > 0.\n"
            "    q_target: (n, 3) positions whose fixed entries are prescribed at the step's end;\n"
            "        None: q0 with the fixed DOFs prescribed at time t + c.")
        .def_property_readonly(
            "c", [](const IncrementalHandle& h) { return h.c; }, "dx/dv (s).")
        .def_property_readonly(
            "w", [](const IncrementalHandle& h) { return h.w; }, "Weight of V.")
        .def(
            "initial_guess",
            [](const IncrementalHandle& h) {
                return vector_copy(h.system().dofs().restrict_to_free(h.v_tilde));
            },
            "The free entries of v_tilde (k,): Backward Euler's first iterate.")
        .def(
            "full_velocity",
            [](IncrementalHandle& h, const py::handle& v) {
                return points_copy(h.objective->full_velocity(h.variables(v, "v")));
            },
            py::arg("v"),
            "(n, 3) velocities: the free entries from v (k,), the fixed ones prescribed.")
        .def(
            "positions",
            [](IncrementalHandle& h, const py::handle& v) {
                return points_copy(h.objective->positions(h.variables(v, "v")));
            },
            py::arg("v"), "(n, 3) positions q0 + c v for the free velocities v (k,).");
    bind_objective_methods(incremental);

    py::class_<StaticHandle> static_potential(
        m, "StaticPotential",
        "The potential V over the free positions x (k,), the fixed DOFs held (C++\n"
        "sinew::time_integration::StaticPotential): the objective of a quasi-static step, whose\n"
        "minimizer is equilibrium (grad V = 0 on the free DOFs).\n\n"
        "Example:\n"
        "    V = sim.static_potential()\n"
        "    x = V.initial_guess()\n"
        "    V.value(x), V.gradient(x), V.hessian(x)");
    static_potential
        .def(py::init(&make_static), py::arg("simulation"), py::arg("q_fixed") = py::none(),
             "Args:\n"
             "    simulation: the Simulation whose model it uses.\n"
             "    q_fixed: (n, 3) positions whose fixed entries are held; None: the current q.")
        .def(
            "initial_guess",
            [](const StaticHandle& h) {
                return vector_copy(h.system().dofs().restrict_to_free(h.q0));
            },
            "The free entries of q_fixed (k,).")
        .def(
            "positions",
            [](StaticHandle& h, const py::handle& x) {
                return points_copy(h.objective->positions(h.variables(x, "x")));
            },
            py::arg("x"), "(n, 3) positions with the free entries from x (k,).");
    bind_objective_methods(static_potential);

    auto simulation_class =
        py::reinterpret_borrow<py::class_<SimulationHandle>>(m.attr("Simulation"));
    simulation_class
        .def(
            "incremental_potential",
            [](SimulationHandle& h, const py::handle& q0, const py::handle& v_tilde,
               std::optional<double> c, double w, const py::handle& q_target) {
                return make_incremental(h, q0, v_tilde, c, w, q_target);
            },
            py::arg("q0") = py::none(), py::arg("v_tilde") = py::none(), py::arg("c") = py::none(),
            py::arg("w") = 1.0, py::arg("q_target") = py::none(),
            "IncrementalPotential(self, ...): by default Backward Euler's step objective at the\n"
            "current state.")
        .def(
            "static_potential",
            [](SimulationHandle& h, const py::handle& q_fixed) { return make_static(h, q_fixed); },
            py::arg("q_fixed") = py::none(),
            "StaticPotential(self, q_fixed): V over the free positions.");

    auto model_class = py::reinterpret_borrow<py::class_<ModelView>>(m.attr("Model"));
    model_class.def(
        "mass_matrix",
        [](const ModelView& mv, bool full) {
            const time_integration::MechanicalSystem& system =
                mv.owner->simulation().model().system();
            Eigen::SparseMatrix<double> M = system.pattern->make_matrix();
            time_integration::mass_hessian_entries(system).assign_to(
                std::span<double>(M.valuePtr(), static_cast<std::size_t>(M.nonZeros())));
            return sparse_matrix(M, full);
        },
        py::arg("full") = true,
        "The mass matrix M on the free DOFs (k x k, lumped or consistent as the scene says), in\n"
        "the Hessian's pattern, stored zeros included (time_integration::mass_hessian_entries).\n\n"
        "Args:\n"
        "    full: True gives the full symmetric matrix, False its upper triangle.\n\n"
        "Returns:\n"
        "    scipy.sparse.csc_matrix; without SciPy, the CSC arrays (data, indices, indptr).");
}

}  // namespace sinew::python
