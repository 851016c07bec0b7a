// Conversions between NumPy arrays and Sinew's Eigen types (bindings.hpp).

#include <sinew/common/error.hpp>

#include <fmt/format.h>

#include "bindings.hpp"

namespace sinew::python {

void value_error(const std::string& message)
{
    throw py::value_error(message);
}

namespace {

DoubleArray as_double_array(const py::handle& a, const char* what)
{
    if (a.is_none()) value_error(fmt::format("{}: expected an array of numbers, got None", what));
    DoubleArray array = DoubleArray::ensure(a);
    if (!array) {
        PyErr_Clear();
        value_error(fmt::format("{}: expected an array of numbers, got {}", what,
                                std::string(py::str(py::type::handle_of(a).attr("__name__")))));
    }
    return array;
}

}  // namespace

std::string shape_text(const py::array& a)
{
    std::string text = "(";
    for (py::ssize_t i = 0; i < a.ndim(); ++i) text += (i ? ", " : "") + std::to_string(a.shape(i));
    return text + (a.ndim() == 1 ? ",)" : ")");
}


Points to_points(const py::handle& a, const char* what, Eigen::Index rows)
{
    const DoubleArray array = as_double_array(a, what);
    if (array.ndim() != 2 || array.shape(1) != 3 || (rows >= 0 && array.shape(0) != rows))
        value_error(fmt::format("{}: expected shape ({}, 3), got {}", what,
                                rows >= 0 ? std::to_string(rows) : std::string("n"),
                                shape_text(array)));
    Points X(array.shape(0), 3);
    std::copy(array.data(), array.data() + array.size(), X.data());
    return X;
}

Vec3 to_vec3(const py::handle& a, const char* what)
{
    const DoubleArray array = as_double_array(a, what);
    if (array.size() != 3 || array.ndim() != 1)
        value_error(
            fmt::format("{}: expected three numbers, got shape {}", what, shape_text(array)));
    return {array.data()[0], array.data()[1], array.data()[2]};
}

VecX to_dofs(const py::handle& a, Eigen::Index num_vertices, const char* what)
{
    const DoubleArray array = as_double_array(a, what);
    const bool points = array.ndim() == 2 && array.shape(0) == num_vertices && array.shape(1) == 3;
    const bool flat = array.ndim() == 1 && array.shape(0) == 3 * num_vertices;
    if (!points && !flat)
        value_error(fmt::format("{}: expected shape ({}, 3) or ({},), got {}", what, num_vertices,
                                3 * num_vertices, shape_text(array)));
    return Eigen::Map<const VecX>(array.data(), array.size());
}

py::array_t<double> points_view(const VecX& q, py::handle owner, bool writeable)
{
    const py::ssize_t n = q.size() / 3;
    py::array_t<double> view(
        {n, py::ssize_t{3}},
        {static_cast<py::ssize_t>(3 * sizeof(double)), static_cast<py::ssize_t>(sizeof(double))},
        q.data(), owner);
    if (!writeable)
        py::detail::array_proxy(view.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
    return view;
}

py::array_t<double> points_copy(const VecX& q)
{
    py::array_t<double> out({static_cast<py::ssize_t>(q.size() / 3), py::ssize_t{3}});
    std::copy(q.data(), q.data() + q.size(), out.mutable_data());
    return out;
}

py::array_t<double> vector_copy(const VecX& v)
{
    py::array_t<double> out(static_cast<py::ssize_t>(v.size()));
    std::copy(v.data(), v.data() + v.size(), out.mutable_data());
    return out;
}

py::array_t<int> vector_copy(const VecXi& v)
{
    py::array_t<int> out(static_cast<py::ssize_t>(v.size()));
    std::copy(v.data(), v.data() + v.size(), out.mutable_data());
    return out;
}

namespace {

/// An (m, Columns) int32 row-major matrix from an integer array-like.
template <int Columns>
Eigen::Matrix<int, Eigen::Dynamic, Columns, Eigen::RowMajor> to_index_rows(const py::handle& a,
                                                                           const char* what)
{
    const IntArray array = IntArray::ensure(a);
    if (!array || array.ndim() != 2 || array.shape(1) != Columns) {
        PyErr_Clear();
        value_error(fmt::format("{}: expected an integer array of shape (m, {})", what, Columns));
    }
    Eigen::Matrix<int, Eigen::Dynamic, Columns, Eigen::RowMajor> M(array.shape(0), Columns);
    std::copy(array.data(), array.data() + array.size(), M.data());
    return M;
}

}  // namespace

Tets to_tets(const py::handle& a, const char* what)
{
    return to_index_rows<4>(a, what);
}

Triangles to_triangles(const py::handle& a, const char* what)
{
    return to_index_rows<3>(a, what);
}

Mat3 to_mat3(const double* row_major)
{
    return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(row_major);
}

void from_mat3(const Mat3& M, double* out)
{
    Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> row_major(out);
    row_major = M;
}

py::object sparse_matrix(const Eigen::SparseMatrix<double>& upper, bool full)
{
    Eigen::SparseMatrix<double> M;
    if (full)
        M = upper.selfadjointView<Eigen::Upper>();
    else
        M = upper;
    M.makeCompressed();
    const auto nnz = static_cast<py::ssize_t>(M.nonZeros());
    py::array_t<double> data(nnz);
    py::array_t<int> indices(nnz);
    py::array_t<int> indptr(static_cast<py::ssize_t>(M.outerSize() + 1));
    std::copy(M.valuePtr(), M.valuePtr() + nnz, data.mutable_data());
    std::copy(M.innerIndexPtr(), M.innerIndexPtr() + nnz, indices.mutable_data());
    std::copy(M.outerIndexPtr(), M.outerIndexPtr() + M.outerSize() + 1, indptr.mutable_data());
    py::tuple arrays = py::make_tuple(data, indices, indptr);
    py::module_ sparse;
    try {
        sparse = py::module_::import("scipy.sparse");
    } catch (const py::error_already_set& e) {
        if (!e.matches(PyExc_ImportError)) throw;
        return arrays;  // documented: (data, indices, indptr) without SciPy
    }
    return sparse.attr("csc_matrix")(arrays, py::arg("shape") = py::make_tuple(M.rows(), M.cols()));
}

materials::PsdProjection to_projection(const py::handle& value)
{
    if (py::isinstance<materials::PsdProjection>(value))
        return value.cast<materials::PsdProjection>();
    if (value.is_none()) return materials::PsdProjection::NONE;
    if (py::isinstance<py::str>(value)) {
        const std::string name = value.cast<std::string>();
        if (name == "none") return materials::PsdProjection::NONE;
        if (name == "clamp") return materials::PsdProjection::CLAMP;
        if (name == "abs") return materials::PsdProjection::ABS;
        value_error(fmt::format("unknown PSD projection '{}'; available: none, clamp, abs", name));
    }
    throw py::type_error("projection must be a PsdProjection or one of 'none', 'clamp', 'abs'");
}

}  // namespace sinew::python
