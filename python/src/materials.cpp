// sinew::materials for Python: the models' ψ, P and ∂²ψ/∂F² on arrays of F, parameter
// conversions and PSD projection.

#include <sinew/common/error.hpp>
#include <sinew/materials/lame.hpp>
#include <sinew/materials/material.hpp>
#include <sinew/materials/psd_projection.hpp>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <pybind11/stl.h>

#include "bindings.hpp"

namespace sinew::python {
namespace {

using materials::Material;
using materials::PsdProjection;

/// Deformation gradients and parameter rows of one call, in the library's layout.
struct Batch {
    std::vector<Mat3> F;
    std::vector<double> parameters;  // n × num_parameters, row-major
    bool single = false;             // F was one (3, 3) matrix
};

std::vector<double> parameter_row(const Material& material, const py::handle& parameters)
{
    const DoubleArray p = DoubleArray::ensure(parameters);
    if (!p || p.ndim() != 1 || p.size() != static_cast<py::ssize_t>(material.num_parameters())) {
        PyErr_Clear();
        value_error(fmt::format(
            "parameters: material '{}' takes {} parameters ({}), as a 1-D array", material.name(),
            material.num_parameters(), fmt::join(material.parameter_names(), ", ")));
    }
    return {p.data(), p.data() + p.size()};
}

void check_rows(const Material& material, const std::vector<double>& parameters, std::size_t rows)
{
    const std::size_t k = material.num_parameters();
    for (std::size_t r = 0; r < rows; ++r) {
        const std::string problem = material.check_parameters(parameters.data() + r * k);
        if (!problem.empty())
            value_error(rows == 1 ? fmt::format("parameters: {}", problem)
                                  : fmt::format("parameters[{}]: {}", r, problem));
    }
}

Batch make_batch(const Material& material, const py::handle& F, const py::handle& parameters)
{
    Batch batch;
    const DoubleArray f = DoubleArray::ensure(F);
    if (!f) {
        PyErr_Clear();
        value_error("F: expected an array of numbers of shape (3, 3) or (n, 3, 3)");
    }
    batch.single = f.ndim() == 2 && f.shape(0) == 3 && f.shape(1) == 3;
    const bool many = f.ndim() == 3 && f.shape(1) == 3 && f.shape(2) == 3;
    if (!batch.single && !many)
        value_error("F: expected shape (3, 3) or (n, 3, 3), got " + shape_text(f));
    const py::ssize_t n = batch.single ? 1 : f.shape(0);
    batch.F.resize(static_cast<std::size_t>(n));
    for (py::ssize_t e = 0; e < n; ++e) batch.F[e] = to_mat3(f.data() + 9 * e);

    const std::size_t k = material.num_parameters();
    const DoubleArray p = DoubleArray::ensure(parameters);
    if (!p) {
        PyErr_Clear();
        value_error("parameters: expected an array of numbers");
    }
    const bool one_row = p.ndim() == 1 && p.size() == static_cast<py::ssize_t>(k);
    const bool per_F =
        p.ndim() == 2 && p.shape(0) == n && p.shape(1) == static_cast<py::ssize_t>(k);
    if (!one_row && !per_F)
        value_error(fmt::format(
            "parameters: material '{}' takes {} parameters ({}): expected shape ({},) or "
            "({}, {}), got {}",
            material.name(), k, fmt::join(material.parameter_names(), ", "), k, n, k,
            shape_text(p)));
    if (one_row) {
        check_rows(material, std::vector<double>(p.data(), p.data() + k), 1);
        batch.parameters.resize(static_cast<std::size_t>(n) * k);
        for (py::ssize_t e = 0; e < n; ++e)
            std::copy(p.data(), p.data() + k, batch.parameters.begin() + e * k);
    } else {
        batch.parameters.assign(p.data(), p.data() + p.size());
        check_rows(material, batch.parameters, static_cast<std::size_t>(n));
    }
    return batch;
}

/// Evaluates the requested outputs; returns them as Python objects shaped like the input.
py::tuple evaluate(const Material& material, const py::handle& F, const py::handle& parameters,
                   bool want_psi, bool want_P, bool want_H, PsdProjection projection)
{
    const Batch batch = make_batch(material, F, parameters);
    const std::size_t n = batch.F.size();
    std::vector<double> psi(want_psi ? n : 0);
    std::vector<Mat3> P(want_P ? n : 0);
    std::vector<Mat9> H(want_H ? n : 0);
    {
        py::gil_scoped_release release;
        materials::MaterialBatch b;
        b.F = batch.F;
        b.parameters = batch.parameters.data();
        b.psi = psi;
        b.P = P;
        b.d2psi_dF2 = H;
        b.projection = projection;
        material.evaluate(b);
    }
    const auto count = static_cast<py::ssize_t>(n);
    py::object psi_out = py::none(), P_out = py::none(), H_out = py::none();
    if (want_psi) {
        if (batch.single) {
            psi_out = py::float_(psi[0]);
        } else {
            py::array_t<double> a(count);
            std::copy(psi.begin(), psi.end(), a.mutable_data());
            psi_out = a;
        }
    }
    if (want_P) {
        py::array_t<double> a = batch.single
                                    ? py::array_t<double>({3, 3})
                                    : py::array_t<double>({count, py::ssize_t{3}, py::ssize_t{3}});
        for (std::size_t e = 0; e < n; ++e) from_mat3(P[e], a.mutable_data() + 9 * e);
        P_out = a;
    }
    if (want_H) {
        py::array_t<double> a = batch.single
                                    ? py::array_t<double>({9, 9})
                                    : py::array_t<double>({count, py::ssize_t{9}, py::ssize_t{9}});
        for (std::size_t e = 0; e < n; ++e)
            Eigen::Map<Eigen::Matrix<double, 9, 9, Eigen::RowMajor>>(a.mutable_data() + 81 * e) =
                H[e];
        H_out = a;
    }
    return py::make_tuple(psi_out, P_out, H_out);
}

constexpr const char* ARRAY_ARGS =
    "Args:\n"
    "    F: one deformation gradient, shape (3, 3) with F[i, j] = F_ij, or n of them, shape\n"
    "        (n, 3, 3).\n"
    "    parameters: one parameter row for all (shape (k,), in the order of\n"
    "        parameter_names), or one per F (shape (n, k)); see parameters_from_lame.\n";

}  // namespace

void bind_materials(py::module_& m)
{
    py::enum_<PsdProjection>(
        m, "PsdProjection",
        "How a Hessian d2psi_dF2 is made positive semi-definite for Newton's method.\n"
        "Wherever a projection is asked for, its name works too: 'none', 'clamp', 'abs'.")
        .value("NONE", PsdProjection::NONE, "The exact Hessian (may be indefinite).")
        .value("CLAMP", PsdProjection::CLAMP, "Negative eigenvalues set to zero.")
        .value("ABS", PsdProjection::ABS, "Negative eigenvalues replaced by their absolute value.");

    py::class_<Material, std::shared_ptr<Material>>(
        m, "Material",
        "A hyperelastic material model (C++ sinew::materials::Material): energy density psi(F),\n"
        "first Piola-Kirchhoff stress P = dpsi/dF and its derivative d2psi_dF2 (9 x 9 in the "
        "vec(F)\n"
        "column-major convention: H[i + 3j, k + 3l] = d2psi / dF_ij dF_kl). Stateless: the\n"
        "parameters come with every call, one row per F if they differ (heterogeneous bodies).\n\n"
        "Example:\n"
        "    material = sinew.Material('neo_hookean')\n"
        "    p = material.parameters_from_young_poisson(1e6, 0.45)\n"
        "    F = np.eye(3) + 0.01 * np.random.randn(100, 3, 3)\n"
        "    psi = material.psi(F, p)          # (100,)\n"
        "    P = material.P(F, p)              # (100, 3, 3)\n"
        "    H = material.d2psi_dF2(F, p)      # (100, 9, 9)")
        .def(py::init([](const std::string& name) {
                 return std::shared_ptr<Material>(materials::make_material(name));
             }),
             py::arg("name"),
             "The model registered under `name` (see available_materials()).\n\n"
             "Raises:\n"
             "    Error: unknown name; the message lists the available ones.")
        .def_property_readonly(
            "name", [](const Material& mat) { return std::string(mat.name()); },
            "Registry name, e.g. 'neo_hookean'.")
        .def_property_readonly(
            "description", [](const Material& mat) { return std::string(mat.description()); },
            "One line with the energy density formula.")
        .def_property_readonly(
            "parameter_names",
            [](const Material& mat) {
                std::vector<std::string> names;
                for (std::string_view name : mat.parameter_names()) names.emplace_back(name);
                return names;
            },
            "Names of the model's own parameters, in the order of a parameter row.")
        .def_property_readonly("num_parameters", &Material::num_parameters,
                               "k, the length of a parameter row.")
        .def_property_readonly("tolerates_inversion", &Material::tolerates_inversion,
                               "True if psi stays finite for det F <= 0.")
        .def_property_readonly(
            "normalized_at_rest", &Material::normalized_at_rest,
            "True if psi(I) = 0 and P(I) = 0 for every admissible parameter row.")
        .def_property_readonly("has_analytic_projection", &Material::has_analytic_projection,
                               "True if the PSD projection comes from a closed-form eigensystem.")
        .def(
            "parameters_from_lame",
            [](const Material& mat, double mu, double lambda) {
                const std::vector<double> row = mat.parameters_from_lame(mu, lambda);
                py::array_t<double> out(static_cast<py::ssize_t>(row.size()));
                std::copy(row.begin(), row.end(), out.mutable_data());
                return out;
            },
            py::arg("mu"), py::arg("lambda_"),
            "The model's parameter row whose small-strain limit is linear elasticity with Lame\n"
            "parameters (mu, lambda) (each model documents its mapping).\n\n"
            "Args:\n"
            "    mu: shear modulus (Pa).\n"
            "    lambda_: first Lame parameter (Pa).\n\n"
            "Returns:\n"
            "    (k,) float64 parameter row.")
        .def(
            "parameters_from_young_poisson",
            [](const Material& mat, double E, double nu) {
                const materials::Lame lame = materials::lame_from_young_poisson(E, nu);
                const std::vector<double> row = mat.parameters_from_lame(lame.mu, lame.lambda);
                py::array_t<double> out(static_cast<py::ssize_t>(row.size()));
                std::copy(row.begin(), row.end(), out.mutable_data());
                return out;
            },
            py::arg("youngs_modulus"), py::arg("poisson_ratio"),
            "parameters_from_lame of the Lame parameters of (E, nu).\n\n"
            "Args:\n"
            "    youngs_modulus: E in Pa, finite and > 0.\n"
            "    poisson_ratio: nu, finite, in (-1, 0.5).\n\n"
            "Raises:\n"
            "    Error: naming the bad parameter and its value.")
        .def(
            "small_strain_moduli",
            [](const Material& mat, const py::handle& parameters) {
                const std::vector<double> row = parameter_row(mat, parameters);
                const materials::SmallStrainModuli moduli = mat.small_strain_moduli(row.data());
                py::dict d;
                d["shear"] = moduli.shear;
                d["bulk"] = moduli.bulk;
                return d;
            },
            py::arg("parameters"),
            "Shear modulus G and bulk modulus K of the small-strain limit of a parameter row, as\n"
            "{'shear': G, 'bulk': K} (Pa).")
        .def(
            "check_parameters",
            [](const Material& mat, const py::handle& parameters) {
                const std::vector<double> row = parameter_row(mat, parameters);
                return mat.check_parameters(row.data());
            },
            py::arg("parameters"),
            "'' if the parameter row is admissible, else a message naming the bad parameter.")
        .def(
            "psi",
            [](const Material& mat, const py::handle& F, const py::handle& parameters) {
                return py::object(
                    evaluate(mat, F, parameters, true, false, false, PsdProjection::NONE)[0]);
            },
            py::arg("F"), py::arg("parameters"),
            (std::string("Energy density psi(F) in J/m^3 (+inf where the model forbids F, e.g. det "
                         "F <= 0).\n\n") +
             ARRAY_ARGS +
             "\nReturns:\n"
             "    float for one F, (n,) float64 for n.\n\n"
             "Raises:\n"
             "    ValueError: a shape that does not fit, or an inadmissible parameter row.")
                .c_str())
        .def(
            "P",
            [](const Material& mat, const py::handle& F, const py::handle& parameters) {
                return py::object(
                    evaluate(mat, F, parameters, false, true, false, PsdProjection::NONE)[1]);
            },
            py::arg("F"), py::arg("parameters"),
            (std::string(
                 "First Piola-Kirchhoff stress P = dpsi/dF (Pa), P[i, j] = dpsi/dF_ij.\n\n") +
             ARRAY_ARGS +
             "\nReturns:\n"
             "    (3, 3) for one F, (n, 3, 3) for n.")
                .c_str())
        .def(
            "d2psi_dF2",
            [](const Material& mat, const py::handle& F, const py::handle& parameters,
               const py::handle& projection) {
                return py::object(
                    evaluate(mat, F, parameters, false, false, true, to_projection(projection))[2]);
            },
            py::arg("F"), py::arg("parameters"), py::arg("projection") = "none",
            (std::string("The Hessian d2psi/dF2, H[i + 3j, k + 3l] = d2psi / dF_ij dF_kl (vec(F) "
                         "column-major).\n\n") +
             ARRAY_ARGS +
             "    projection: 'none' (exact), 'clamp' or 'abs' (PSD projections), or a "
             "PsdProjection.\n"
             "\nReturns:\n"
             "    (9, 9) for one F, (n, 9, 9) for n.")
                .c_str())
        .def(
            "evaluate",
            [](const Material& mat, const py::handle& F, const py::handle& parameters,
               const py::handle& projection) {
                return evaluate(mat, F, parameters, true, true, true, to_projection(projection));
            },
            py::arg("F"), py::arg("parameters"), py::arg("projection") = "none",
            (std::string("psi, P and d2psi_dF2 in one batched call (what the assembly does).\n\n") +
             ARRAY_ARGS +
             "    projection: applied to d2psi_dF2, as there.\n"
             "\nReturns:\n"
             "    (psi, P, d2psi_dF2), shaped as by the three functions.")
                .c_str())
        .def(
            "hessian_eigensystem",
            [](const Material& mat, const py::handle& F,
               const py::handle& parameters) -> py::object {
                const Batch batch = make_batch(mat, F, parameters);
                if (!batch.single) value_error("F: hessian_eigensystem takes one (3, 3) matrix");
                const auto system = mat.hessian_eigensystem(batch.F[0], batch.parameters.data());
                if (!system) return py::none();
                py::array_t<double> values(9);
                std::copy(system->eigenvalues.data(), system->eigenvalues.data() + 9,
                          values.mutable_data());
                py::array_t<double> vectors({9, 9});
                Eigen::Map<Eigen::Matrix<double, 9, 9, Eigen::RowMajor>>(vectors.mutable_data()) =
                    system->eigenvectors;
                return py::make_tuple(values, vectors);
            },
            py::arg("F"), py::arg("parameters"),
            "The closed-form eigensystem d2psi_dF2 = Q diag(lambda) Q^T at one F, for a model that "
            "has\n"
            "one (has_analytic_projection), else None.\n\n"
            "Returns:\n"
            "    (eigenvalues (9,), Q (9, 9)) with column i of Q the i-th eigenvector (vec order), "
            "or None.")
        .def("__repr__",
             [](const Material& mat) { return fmt::format("<sinew.Material '{}'>", mat.name()); });

    m.def("available_materials", &materials::available_materials,
          "Names accepted by Material() / make_material(), in a stable order: linear, corotated,\n"
          "stvk, neo_hookean, neo_hookean_isochoric, stable_neo_hookean.");
    m.def(
        "make_material",
        [](const std::string& name) {
            return std::shared_ptr<Material>(materials::make_material(name));
        },
        py::arg("name"),
        "The model registered under `name` (the same as Material(name)).\n\n"
        "Raises:\n"
        "    Error: unknown name; the message lists the available ones.");
    m.def(
        "lame_from_young_poisson",
        [](double E, double nu) {
            const materials::Lame lame = materials::lame_from_young_poisson(E, nu);
            return py::make_tuple(lame.mu, lame.lambda);
        },
        py::arg("youngs_modulus"), py::arg("poisson_ratio"),
        "Lame parameters of (E, nu): mu = E / (2(1 + nu)), lambda = E nu / ((1 + nu)(1 - 2 "
        "nu)).\n\n"
        "Returns:\n"
        "    (mu, lambda) in Pa.\n\n"
        "Raises:\n"
        "    Error: E not finite and > 0, or nu not finite in (-1, 0.5); the message names it.");
    m.def(
        "young_poisson_from_lame",
        [](double mu, double lambda) {
            const materials::YoungPoisson yp = materials::young_poisson_from_lame({mu, lambda});
            return py::make_tuple(yp.young_modulus, yp.poisson_ratio);
        },
        py::arg("mu"), py::arg("lambda_"),
        "(E, nu) of Lame parameters; the inverse of lame_from_young_poisson.\n\n"
        "Raises:\n"
        "    Error: mu not finite and > 0, or a bulk modulus lambda + 2 mu / 3 <= 0.");
    m.def(
        "project_psd",
        [](const py::handle& H, const py::handle& projection) {
            const DoubleArray h = DoubleArray::ensure(H);
            if (!h) {
                PyErr_Clear();
                value_error("H: expected an array of numbers");
            }
            const bool single = h.ndim() == 2 && h.shape(0) == 9 && h.shape(1) == 9;
            if (!single && !(h.ndim() == 3 && h.shape(1) == 9 && h.shape(2) == 9))
                value_error("H: expected shape (9, 9) or (n, 9, 9), got " + shape_text(h));
            const materials::PsdProjection how = to_projection(projection);
            py::array_t<double> out(std::vector<py::ssize_t>(h.shape(), h.shape() + h.ndim()));
            const py::ssize_t n = single ? 1 : h.shape(0);
            for (py::ssize_t e = 0; e < n; ++e) {
                Mat9 M = Eigen::Map<const Eigen::Matrix<double, 9, 9, Eigen::RowMajor>>(h.data() +
                                                                                        81 * e);
                materials::project_psd(M, how);
                Eigen::Map<Eigen::Matrix<double, 9, 9, Eigen::RowMajor>>(out.mutable_data() +
                                                                         81 * e) = M;
            }
            return out;
        },
        py::arg("H"), py::arg("projection") = "clamp",
        "Projects symmetric 9 x 9 matrices onto the PSD cone by a numeric eigen-clamp.\n\n"
        "Args:\n"
        "    H: (9, 9) or (n, 9, 9) symmetric matrices (the lower triangle is read).\n"
        "    projection: 'clamp' (negative eigenvalues to 0), 'abs' (to |lambda|) or 'none'.\n\n"
        "Returns:\n"
        "    The projected copy, same shape; a matrix already PSD comes back bit-for-bit.");
}

}  // namespace sinew::python
