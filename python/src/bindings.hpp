#pragma once
/// @file
/// Shared pieces of the Python bindings (the extension module sinew._sinew): one bind_<module>()
/// per library module, in the order module.cpp calls them, and the conversions between NumPy
/// arrays and Sinew's Eigen types that every binding file uses.
///
/// Array conventions (docs/conventions.md, seen from Python):
///   - vertex data is an (n, 3) C-contiguous float64 array, row i = vertex i, so it is a view of
///     the interleaved DOF vector q = (x0, y0, z0, x1, ...) without a copy;
///   - a deformation gradient F is a (3, 3) array with F[i, j] = F_ij (NumPy's row-major order;
///     the bindings transpose into Eigen's column-major Mat3);
///   - ∂²ψ/∂F² is (9, 9) in the vec(F) column-major convention: H[i + 3j, k + 3l].

#include <sinew/common/types.hpp>
#include <sinew/materials/psd_projection.hpp>

#include <Eigen/SparseCore>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <string>
#include <vector>

namespace sinew::python {

namespace py = pybind11;

void bind_common(py::module_& m);
void bind_mesh(py::module_& m);
void bind_materials(py::module_& m);
void bind_scene(py::module_& m);
void bind_energies(py::module_& m);
void bind_time_integration(py::module_& m);
void bind_output(py::module_& m);
void bind_simulation(py::module_& m);

/// A float64 array in C order, converted from any array-like on the way in.
using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;
/// An int32 array in C order, converted from any array-like on the way in.
using IntArray = py::array_t<int, py::array::c_style | py::array::forcecast>;

/// Raises ValueError (through pybind11) with `message`.
[[noreturn]] void value_error(const std::string& message);

/// #V×3 points from an (n, 3) array-like.
/// @param a  the array-like;  @param what  its name in the ValueError a bad shape raises
/// @param rows  the required n, or −1 for any
/// An array's shape as Python prints it: "(4, 3)", "(9,)".
std::string shape_text(const py::array& a);

Points to_points(const py::handle& a, const char* what, Eigen::Index rows = -1);

/// A 3-vector from a sequence of three numbers; ValueError naming `what` otherwise.
Vec3 to_vec3(const py::handle& a, const char* what);

/// A 3#V DOF vector from an (n, 3) or a flat (3n,) array-like with n = num_vertices.
VecX to_dofs(const py::handle& a, Eigen::Index num_vertices, const char* what);

/// An (n, 3) float64 array viewing the interleaved vector q (no copy).
/// @param q  3n entries that must stay valid, at the same address, while `owner` lives
/// @param owner  the Python object whose lifetime keeps q's storage alive (the array's base)
/// @param writeable  false gives a read-only array
py::array_t<double> points_view(const VecX& q, py::handle owner, bool writeable);

/// An (n, 3) float64 array owning a copy of the interleaved vector q.
py::array_t<double> points_copy(const VecX& q);

/// A 1-D array owning a copy of v.
py::array_t<double> vector_copy(const VecX& v);
py::array_t<int> vector_copy(const VecXi& v);

/// An (n, k) int32 array owning a copy of a row-major integer matrix (tets, triangles).
template <int Columns>
py::array_t<int> rows_copy(const Eigen::Matrix<int, Eigen::Dynamic, Columns, Eigen::RowMajor>& M)
{
    py::array_t<int> out({static_cast<py::ssize_t>(M.rows()), static_cast<py::ssize_t>(Columns)});
    std::copy(M.data(), M.data() + M.size(), out.mutable_data());
    return out;
}

/// #T×4 tets from an (m, 4) integer array-like; ValueError naming `what` otherwise.
Tets to_tets(const py::handle& a, const char* what);
/// #F×3 triangles from an (f, 3) integer array-like; ValueError naming `what` otherwise.
Triangles to_triangles(const py::handle& a, const char* what);

/// A 3×3 matrix from a (3, 3) array with A[i, j] = A_ij.
Mat3 to_mat3(const double* row_major);
/// Writes M row-major (A[i, j] = M_ij) to `out` (9 doubles).
void from_mat3(const Mat3& M, double* out);

/// A symmetric sparse matrix stored by its upper triangle (Sinew's convention), for Python:
/// a scipy.sparse.csc_matrix when SciPy imports, else the tuple (data, indices, indptr) of
/// its CSC arrays.
/// @param upper  square matrix, upper triangle stored (row ≤ column)
/// @param full  true: both triangles (the full symmetric matrix); false: the upper triangle
py::object sparse_matrix(const Eigen::SparseMatrix<double>& upper, bool full);

/// A PsdProjection from the enum or its name ("none", "clamp", "abs").
materials::PsdProjection to_projection(const py::handle& value);

/// Sends the library messages queued while Python was not holding the GIL to Python's
/// logging module (logger "sinew"). Call with the GIL held.
void flush_log();

/// Call guard for bound functions: flushes queued log messages when the call returns.
struct FlushLog {
    FlushLog() = default;
    FlushLog(const FlushLog&) = delete;
    FlushLog& operator=(const FlushLog&) = delete;
    ~FlushLog();
};

}  // namespace sinew::python
