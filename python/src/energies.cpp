// sinew::energies for Python: the spring handles (drag a vertex) and nodal forces of a
// simulation's model, changed between steps.

#include <sinew/energies/nodal_forces.hpp>
#include <sinew/energies/spring_handles.hpp>

#include <fmt/format.h>

#include "bindings.hpp"
#include "handles.hpp"

namespace sinew::python {
namespace {

energies::SpringHandles& springs(const SpringHandlesView& view)
{
    return view.owner->simulation().model().handles();
}
energies::NodalForces& forces(const NodalForcesView& view)
{
    return view.owner->simulation().model().nodal_forces();
}

int checked_vertex(const NodalForcesView& view, int vertex)
{
    const int n = view.owner->simulation().model().mesh().num_vertices();
    if (vertex < 0 || vertex >= n)
        throw py::index_error(
            fmt::format("vertex {} is out of range (the mesh has {} vertices)", vertex, n));
    return vertex;
}

/// Sets vertex v's force to exactly f through NodalForces::add_force (the only mutator): the
/// difference is added, and added again in the rare case round-off left the sum off by an ulp.
void set_force(energies::NodalForces& nodal, int v, const Vec3& f)
{
    for (int attempt = 0; attempt < 4; ++attempt) {
        const Vec3 current = nodal.force(v);
        if (current == f) return;
        nodal.add_force(v, f - current);
    }
}

py::dict handle_dict(const energies::SpringHandles::Handle& h)
{
    py::dict d;
    d["vertex"] = h.vertex;
    d["target"] = py::make_tuple(h.target.x(), h.target.y(), h.target.z());
    d["stiffness"] = h.stiffness;
    return d;
}

}  // namespace

void bind_energies(py::module_& m)
{
    py::class_<SpringHandlesView>(
        m, "SpringHandles",
        "Zero-rest-length springs pulling vertices toward targets, V_s = sum 1/2 k_i |x_v - "
        "t_i|^2\n"
        "(C++ sinew::energies::SpringHandles): the mechanism behind mouse dragging. Attach, move\n"
        "and release them between steps. The scene's 'springs' loads are handles too.\n\n"
        "Example:\n"
        "    handles = sim.model.handles\n"
        "    h = handles.attach(vertex=12, target=sim.q[12] + [0, 0.1, 0], stiffness=1e3)\n"
        "    sim.step()\n"
        "    handles.move(h, [1.0, 0.3, 0.0]); sim.step()\n"
        "    handles.release(h)")
        .def(
            "attach",
            [](const SpringHandlesView& view, int vertex, const py::handle& target,
               double stiffness) {
                const int id = springs(view).attach(vertex, to_vec3(target, "target"), stiffness);
                view.owner->note_handle_id(id);
                return id;
            },
            py::arg("vertex"), py::arg("target"), py::arg("stiffness"),
            "Attaches a spring from `vertex` to `target`.\n\n"
            "Args:\n"
            "    vertex: the vertex index.\n"
            "    target: where the spring pulls it (3 numbers, m).\n"
            "    stiffness: k in N/m, > 0.\n\n"
            "Returns:\n"
            "    The handle's id, for move() and release().\n\n"
            "Raises:\n"
            "    Error: stiffness not positive and finite, target not finite, or vertex out of "
            "range.")
        .def(
            "move",
            [](const SpringHandlesView& view, int id, const py::handle& target) {
                springs(view).move(id, to_vec3(target, "target"));
            },
            py::arg("id"), py::arg("target"),
            "Moves the target of handle `id` (3 numbers, m).\n\n"
            "Raises:\n"
            "    Error: there is no such handle.")
        .def(
            "release", [](const SpringHandlesView& view, int id) { springs(view).release(id); },
            py::arg("id"),
            "Removes handle `id`.\n\n"
            "Raises:\n"
            "    Error: there is no such handle.")
        .def_property_readonly(
            "handles",
            [](const SpringHandlesView& view) {
                py::dict d;
                for (const auto& [id, h] : springs(view).handles())
                    d[py::int_(id)] = handle_dict(h);
                return d;
            },
            "The live handles: {id: {'vertex': int, 'target': (x, y, z), 'stiffness': float}}.")
        .def(
            "__len__", [](const SpringHandlesView& view) { return springs(view).handles().size(); },
            "Number of live handles.")
        .def(
            "__contains__",
            [](const SpringHandlesView& view, int id) {
                return springs(view).handles().count(id) > 0;
            },
            py::arg("id"), "True if handle `id` is live.")
        .def(
            "energy",
            [](const SpringHandlesView& view) { return springs(view).value(view.owner->q()); },
            "V_s at the current positions (J).")
        .def("__repr__", [](const SpringHandlesView& view) {
            return fmt::format("<sinew.SpringHandles: {} handles>", springs(view).handles().size());
        });

    py::class_<NodalForcesView>(
        m, "NodalForces",
        "Constant nodal forces as a potential, V_f = -sum f_i . x_i (C++\n"
        "sinew::energies::NodalForces). The scene's 'forces' loads start here; change them\n"
        "between steps. Simulation.set_load_scale scales them (and gravity).")
        .def_property_readonly(
            "forces",
            [](const NodalForcesView& view) { return points_copy(forces(view).forces()); },
            "(n, 3) nodal forces in N (a copy; unscaled).")
        .def(
            "add_force",
            [](const NodalForcesView& view, int vertex, const py::handle& force) {
                forces(view).add_force(checked_vertex(view, vertex), to_vec3(force, "force"));
            },
            py::arg("vertex"), py::arg("force"),
            "Adds `force` (3 numbers, N) to the force on `vertex`.")
        .def(
            "set_force",
            [](const NodalForcesView& view, int vertex, const py::handle& force) {
                set_force(forces(view), checked_vertex(view, vertex), to_vec3(force, "force"));
            },
            py::arg("vertex"), py::arg("force"),
            "Sets the force on `vertex` to `force` (3 numbers, N).")
        .def(
            "set_forces",
            [](const NodalForcesView& view, const py::handle& all) {
                const int n = view.owner->simulation().model().mesh().num_vertices();
                const VecX f = to_dofs(all, n, "forces");
                for (int v = 0; v < n; ++v) set_force(forces(view), v, f.segment<3>(3 * v));
            },
            py::arg("forces"), "Sets every vertex's force from an (n, 3) or (3n,) array (N).")
        .def(
            "clear",
            [](const NodalForcesView& view) {
                const int n = view.owner->simulation().model().mesh().num_vertices();
                for (int v = 0; v < n; ++v) set_force(forces(view), v, Vec3::Zero());
            },
            "Sets every force to zero.")
        .def(
            "energy",
            [](const NodalForcesView& view) { return forces(view).value(view.owner->q()); },
            "V_f at the current positions (J; with the current load scale).")
        .def("__repr__", [](const NodalForcesView& view) {
            const VecX& f = forces(view).forces();
            int loaded = 0;
            for (Eigen::Index v = 0; v < f.size() / 3; ++v)
                loaded += f.segment<3>(3 * v).isZero(0) ? 0 : 1;
            return fmt::format("<sinew.NodalForces: {} loaded vertices>", loaded);
        });
}

}  // namespace sinew::python
