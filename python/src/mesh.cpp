// sinew::mesh for Python: TetMesh, the readers, the box generator, boundary and statistics.

#include <sinew/mesh/boundary_faces.hpp>
#include <sinew/mesh/box_mesh.hpp>
#include <sinew/mesh/mesh_statistics.hpp>
#include <sinew/mesh/read_mesh.hpp>
#include <sinew/mesh/tet_mesh.hpp>
#include <sinew/mesh/validate_mesh.hpp>
#include <sinew/mesh/write_medit.hpp>

#include <fmt/format.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "bindings.hpp"

namespace sinew::python {
namespace {

using mesh::TetMesh;

py::dict statistics_dict(const mesh::MeshStatistics& s)
{
    py::dict d;
    d["num_vertices"] = s.num_vertices;
    d["num_tets"] = s.num_tets;
    d["num_boundary_faces"] = s.num_boundary_faces;
    d["num_unused_vertices"] = s.num_unused_vertices;
    d["bbox_min"] = py::make_tuple(s.bbox_min.x(), s.bbox_min.y(), s.bbox_min.z());
    d["bbox_max"] = py::make_tuple(s.bbox_max.x(), s.bbox_max.y(), s.bbox_max.z());
    d["total_volume"] = s.total_volume;
    d["min_volume"] = s.min_volume;
    d["max_volume"] = s.max_volume;
    d["mean_volume"] = s.mean_volume;
    d["min_quality"] = s.min_quality;
    d["mean_quality"] = s.mean_quality;
    py::list regions;
    for (const mesh::RegionCount& r : s.regions) {
        py::dict region;
        region["tag"] = r.tag;
        region["num_tets"] = r.num_tets;
        region["name"] = r.name;
        regions.append(region);
    }
    d["regions"] = regions;
    return d;
}

/// A read-only (rows, k) view of a row-major matrix owned by the TetMesh object `owner`.
template <typename Scalar>
py::array read_only_view(const Scalar* data, Eigen::Index rows, Eigen::Index cols, py::handle owner)
{
    std::vector<py::ssize_t> shape = {static_cast<py::ssize_t>(rows)};
    std::vector<py::ssize_t> strides = {static_cast<py::ssize_t>(cols * sizeof(Scalar))};
    if (cols > 1) {
        shape.push_back(static_cast<py::ssize_t>(cols));
        strides.push_back(static_cast<py::ssize_t>(sizeof(Scalar)));
    } else {
        strides[0] = sizeof(Scalar);
    }
    py::array_t<Scalar> view(shape, strides, data, owner);
    py::detail::array_proxy(view.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
    return view;
}

}  // namespace

void bind_mesh(py::module_& m)
{
    py::class_<TetMesh>(
        m, "TetMesh",
        "A linear tetrahedral mesh in its rest configuration (C++ sinew::mesh::TetMesh).\n\n"
        "Invariants (checked when one is made from arrays, as read_mesh does): every index\n"
        "in T is in [0, n); every tet has positive volume with its vertex order\n"
        "(det[X1-X0, X2-X0, X3-X0] > 0); region has one tag per tet. The arrays X, T and\n"
        "region are read-only views of the mesh's memory (no copy); make a new mesh to\n"
        "change them.\n\n"
        "Example:\n"
        "    mesh = sinew.box_mesh([0, 0, 0], [1, 0.1, 0.1], [10, 1, 1])\n"
        "    mesh.X.shape, mesh.T.shape    # ((44, 3), (60, 4))")
        .def(py::init([](const py::handle& X, const py::handle& T, const py::handle& region,
                         const std::map<int, std::string>& region_names) {
                 TetMesh mesh;
                 mesh.X = to_points(X, "X");
                 mesh.T = to_tets(T, "T");
                 if (!region.is_none()) {
                     const IntArray tags = IntArray::ensure(region);
                     if (!tags || tags.ndim() != 1) {
                         PyErr_Clear();
                         value_error("region: expected a 1-D integer array");
                     }
                     mesh.region = Eigen::Map<const VecXi>(tags.data(), tags.size());
                 }
                 mesh.region_names = region_names;
                 mesh::validate_mesh(mesh, "<arrays>");
                 return mesh;
             }),
             py::arg("X"), py::arg("T"), py::arg("region") = py::none(),
             py::arg("region_names") = std::map<int, std::string>{}, py::call_guard<FlushLog>(),
             "Makes a mesh from arrays and validates it (validate_mesh).\n\n"
             "Args:\n"
             "    X: (n, 3) rest positions.\n"
             "    T: (m, 4) vertex indices of the tets, 0-based.\n"
             "    region: (m,) region tag per tet; None gives 0 everywhere.\n"
             "    region_names: names of region tags, tag -> name.\n\n"
             "Negatively oriented tets get their last two vertices swapped (with a warning on the\n"
             "'sinew' logger).\n\n"
             "Raises:\n"
             "    InputError: no vertex or tet, a non-finite coordinate, an index out of range, a "
             "tet\n"
             "        repeating a vertex, a degenerate tet, or region of the wrong length; the\n"
             "        message names the vertex or tet.")
        .def_property_readonly(
            "X",
            [](py::object self) {
                const TetMesh& mesh = self.cast<const TetMesh&>();
                return read_only_view(mesh.X.data(), mesh.X.rows(), 3, self);
            },
            "(n, 3) float64 rest positions (read-only view).")
        .def_property_readonly(
            "T",
            [](py::object self) {
                const TetMesh& mesh = self.cast<const TetMesh&>();
                return read_only_view(mesh.T.data(), mesh.T.rows(), 4, self);
            },
            "(m, 4) int32 vertex indices of the tets, 0-based (read-only view).")
        .def_property_readonly(
            "region",
            [](py::object self) {
                const TetMesh& mesh = self.cast<const TetMesh&>();
                return read_only_view(mesh.region.data(), mesh.region.size(), 1, self);
            },
            "(m,) int32 region tag per tet (Gmsh physical group, MEDIT ref); 0 when untagged.")
        .def_readonly(
            "region_names", &TetMesh::region_names,
            "Names of region tags where the file gives them (Gmsh $PhysicalNames): tag -> name.")
        .def_property_readonly("num_vertices", &TetMesh::num_vertices, "n, the number of vertices.")
        .def_property_readonly("num_tets", &TetMesh::num_tets, "m, the number of tets.")
        .def(
            "statistics",
            [](const TetMesh& mesh) { return statistics_dict(mesh::mesh_statistics(mesh)); },
            "Counts, bounding box, volumes and element quality (mesh_statistics) as a dict:\n"
            "num_vertices, num_tets, num_boundary_faces, num_unused_vertices, bbox_min, bbox_max,\n"
            "total_volume, min_volume, max_volume, mean_volume, min_quality, mean_quality (mean\n"
            "ratio: 1 for a regular tet) and regions (a list of {tag, num_tets, name}).")
        .def(
            "boundary_faces",
            [](const TetMesh& mesh) { return rows_copy(mesh::boundary_faces(mesh.T)); },
            "(f, 3) int32 boundary triangles, each oriented so its right-hand normal points out.")
        .def("__repr__", [](const TetMesh& mesh) {
            return fmt::format("<sinew.TetMesh: {} vertices, {} tets>", mesh.num_vertices(),
                               mesh.num_tets());
        });

    m.def(
        "read_mesh", [](const std::filesystem::path& path) { return mesh::read_mesh(path); },
        py::arg("path"), py::call_guard<FlushLog>(),
        "Reads a tetrahedral mesh, choosing the reader by extension (case-insensitive): .mesh\n"
        "(MEDIT), .msh (Gmsh 2.2/4.1, ASCII or binary), .node or .ele (TetGen); then validates it\n"
        "(negative tets reoriented with a warning, degenerate ones rejected).\n\n"
        "Args:\n"
        "    path: the mesh file.\n\n"
        "Returns:\n"
        "    TetMesh satisfying the mesh invariants.\n\n"
        "Raises:\n"
        "    InputError: the file is missing or unreadable, its extension is not supported (the\n"
        "        message lists the formats), or its contents are invalid (with file and line).");
    m.def("supported_mesh_formats", &mesh::supported_mesh_formats,
          "The file extensions read_mesh understands, with each one's format: [('.mesh', 'MEDIT'), "
          "...].");
    m.def(
        "box_mesh",
        [](const py::handle& min_corner, const py::handle& max_corner, const py::handle& cells) {
            const DoubleArray c = DoubleArray::ensure(cells);
            if (!c || c.size() != 3) {
                PyErr_Clear();
                value_error("cells: expected three integers");
            }
            Vec3i n;
            for (int i = 0; i < 3; ++i) {
                if (c.data()[i] != std::floor(c.data()[i]) || std::abs(c.data()[i]) > 1e9)
                    value_error(fmt::format("cells: expected integers, got {}", c.data()[i]));
                n[i] = static_cast<int>(c.data()[i]);
            }
            return mesh::box_mesh(to_vec3(min_corner, "min_corner"),
                                  to_vec3(max_corner, "max_corner"), n);
        },
        py::arg("min_corner"), py::arg("max_corner"), py::arg("cells"),
        "Tetrahedral mesh of the box [min_corner, max_corner], cells[0] x cells[1] x cells[2]\n"
        "cubes, each split into 6 tets (Kuhn subdivision; conforming, all positively oriented).\n\n"
        "Vertex (i, j, k) has index i + (cells[0] + 1) (j + (cells[1] + 1) k).\n\n"
        "Args:\n"
        "    min_corner: lowest corner (3 numbers).\n"
        "    max_corner: highest corner; must exceed min_corner in every coordinate.\n"
        "    cells: cubes along x, y, z; each >= 1.\n\n"
        "Returns:\n"
        "    TetMesh with (cells+1).prod() vertices and 6 cells.prod() tets, region 0.\n\n"
        "Raises:\n"
        "    Error: when the arguments break these preconditions.");
    m.def(
        "boundary_faces",
        [](const py::handle& T) { return rows_copy(mesh::boundary_faces(to_tets(T, "T"))); },
        py::arg("T"),
        "The faces used by exactly one tet: the boundary surface.\n\n"
        "Args:\n"
        "    T: (m, 4) tets, positively oriented (as after read_mesh), indices >= 0.\n\n"
        "Returns:\n"
        "    (f, 3) int32 triangles, right-hand normals pointing out, ordered by owning tet.");
    m.def(
        "mesh_statistics",
        [](const TetMesh& mesh) { return statistics_dict(mesh::mesh_statistics(mesh)); },
        py::arg("mesh"), "The statistics of `mesh` as a dict (see TetMesh.statistics).");
    m.def("write_medit", &mesh::write_medit, py::arg("path"), py::arg("mesh"),
          "Writes `mesh` as an ASCII MEDIT .mesh file (atomically; missing folders are created).\n"
          "read_mesh gives back X, T and region exactly.\n\n"
          "Args:\n"
          "    path: destination .mesh file.\n"
          "    mesh: the mesh.\n\n"
          "Raises:\n"
          "    Error: when the file cannot be written.");
}

}  // namespace sinew::python
