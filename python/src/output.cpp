// sinew::output for Python: the VTU/PVD and OBJ writers, atomic like every Sinew output.

#include <sinew/output/obj_writer.hpp>
#include <sinew/output/vtu_writer.hpp>

#include <fmt/format.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "bindings.hpp"

namespace sinew::python {
namespace {

/// Fields from {name: array} with `entries` rows of 1, 3 or 9 components each.
std::vector<output::Field> to_fields(const py::handle& fields, py::ssize_t entries,
                                     const char* what)
{
    std::vector<output::Field> out;
    if (fields.is_none()) return out;
    for (auto [key, value] : fields.cast<py::dict>()) {
        const std::string name = py::str(key);
        const DoubleArray a = DoubleArray::ensure(value);
        if (!a || a.ndim() < 1 || a.shape(0) != entries) {
            PyErr_Clear();
            value_error(
                fmt::format("{}['{}']: expected an array with {} rows", what, name, entries));
        }
        const py::ssize_t components = entries > 0 ? a.size() / entries : 1;
        if (components != 1 && components != 3 && components != 9)
            value_error(fmt::format("{}['{}']: expected 1, 3 or 9 components per row, got {}", what,
                                    name, components));
        out.push_back({name, static_cast<int>(components),
                       std::vector<double>(a.data(), a.data() + a.size())});
    }
    return out;
}

std::vector<output::IntField> to_int_fields(const py::handle& fields, py::ssize_t entries,
                                            const char* what)
{
    std::vector<output::IntField> out;
    if (fields.is_none()) return out;
    for (auto [key, value] : fields.cast<py::dict>()) {
        const std::string name = py::str(key);
        const IntArray a = IntArray::ensure(value);
        if (!a || a.ndim() != 1 || a.shape(0) != entries) {
            PyErr_Clear();
            value_error(fmt::format("{}['{}']: expected a 1-D integer array of {} entries", what,
                                    name, entries));
        }
        out.push_back({name, std::vector<int>(a.data(), a.data() + a.size())});
    }
    return out;
}

}  // namespace

void bind_output(py::module_& m)
{
    m.def(
        "write_vtu",
        [](const std::filesystem::path& path, const py::handle& x, const py::handle& T,
           const py::handle& point_fields, const py::handle& cell_fields,
           const py::handle& cell_int_fields) {
            const Points X = to_points(x, "x");
            const Tets tets = to_tets(T, "T");
            output::write_vtu(path, X, tets, to_fields(point_fields, X.rows(), "point_fields"),
                              to_fields(cell_fields, tets.rows(), "cell_fields"),
                              to_int_fields(cell_int_fields, tets.rows(), "cell_int_fields"));
        },
        py::arg("path"), py::arg("x"), py::arg("T"), py::arg("point_fields") = py::none(),
        py::arg("cell_fields") = py::none(), py::arg("cell_int_fields") = py::none(),
        "Writes a VTK XML UnstructuredGrid (.vtu, binary base64) of a tet mesh, atomically.\n\n"
        "Args:\n"
        "    path: the .vtu file.\n"
        "    x: (n, 3) positions.\n"
        "    T: (m, 4) tets.\n"
        "    point_fields: {name: (n,), (n, 3) or (n, 3, 3) array}.\n"
        "    cell_fields: {name: (m,), (m, 3) or (m, 3, 3) array}.\n"
        "    cell_int_fields: {name: (m,) integer array}.");
    m.def("write_pvd", &output::write_pvd, py::arg("path"), py::arg("frames"),
          "Writes a ParaView .pvd collection, atomically.\n\n"
          "Args:\n"
          "    path: the .pvd file.\n"
          "    frames: [(time, file relative to the .pvd), ...].");
    m.def(
        "write_obj",
        [](const std::filesystem::path& path, const py::handle& x, const py::handle& F) {
            output::write_obj(path, to_points(x, "x"), to_triangles(F, "F"));
        },
        py::arg("path"), py::arg("x"), py::arg("F"),
        "Writes a Wavefront OBJ of triangles F over positions x, keeping only the vertices F uses\n"
        "(renumbered in increasing order), atomically.\n\n"
        "Args:\n"
        "    path: the .obj file.\n"
        "    x: (n, 3) positions.\n"
        "    F: (f, 3) triangles (outward by the right-hand rule).");
}

}  // namespace sinew::python
