#include <sinew/scene/scene_spec.hpp>

#include <algorithm>
#include <optional>

#include <sinew/optimization/linear_solver.hpp>
#include <sinew/scene/scene.hpp>

namespace sinew::scene {
namespace {

Spec selector_spec(const std::string& doc, const std::string& index_doc)
{
    return Spec::object(doc)
        .field("all", Spec::boolean("Select everything (must be true)."))
        .field("box", Spec::object("Axis-aligned box on the rest shape.")
                          .field("min", Spec::vec3("Minimum corner (m).").required())
                          .field("max", Spec::vec3("Maximum corner (m).").required()))
        .field("sphere", Spec::object("Ball on the rest shape.")
                             .field("center", Spec::vec3("Centre (m).").required())
                             .field("radius", Spec::number("Radius (m).").required().minimum(0, true)))
        .field("half_space",
               Spec::object("Half-space {X : (X − point)·normal ≤ 0} on the rest shape.")
                   .field("point", Spec::vec3("A point on the bounding plane (m).").required())
                   .field("normal", Spec::vec3("Outward normal of the selected half-space.").required()))
        .field("side", Spec::string("A side of the rest shape's bounding box: everything within "
                                    "`tolerance` of it.")
                           .choices({"x_min", "x_max", "y_min", "y_max", "z_min", "z_max"}))
        .field("tolerance", Spec::number("For `side`: distance from the side, as a fraction of "
                                         "the bounding-box diagonal.")
                                .default_value(1e-3)
                                .minimum(0))
        .field("regions", Spec::array("Mesh regions by tag (Gmsh physical group, MEDIT ref) or by "
                                      "name (Gmsh $PhysicalNames).",
                                      Spec::integer_or_string("A region tag or name."))
                              .min_items(1))
        .field("indices", Spec::array(index_doc, Spec::integer("An index.").minimum(0)).min_items(1))
        .exactly_one_of({"all", "box", "sphere", "half_space", "side", "regions", "indices"});
}

/// The meaning of each model parameter a material's `parameters` may set (the formulas are in
/// the models' headers, src/sinew/materials/<model>.hpp), with bounds that hold for every model
/// that has it; each model checks its whole row per element as well.
struct ParameterDoc {
    const char* name;
    const char* doc;
    std::optional<double> minimum{};
    std::optional<double> maximum{};
};
const std::vector<ParameterDoc>& parameter_docs()
{
    static const std::vector<ParameterDoc> docs{
        {"mu", "Shear modulus μ (Pa); for `holzapfel_gasser_ogden` that of the matrix.", 0.0},
        {"lambda", "The model's volumetric parameter λ (Pa): Lamé's λ, or the coefficient of "
                   "λ/2 (ln J)² (`fung`: small-strain bulk modulus λ + 2μb + 2μ/3)."},
        {"C", "`neo_hookean_isochoric`: deviatoric coefficient C (Pa).", 0.0},
        {"D", "`neo_hookean_isochoric`: volumetric coefficient D (Pa).", 0.0},
        {"mu_prime", "`stable_neo_hookean`: μ' (Pa).", 0.0},
        {"lambda_prime", "`stable_neo_hookean`: λ' (Pa)."},
        {"c10", "`mooney_rivlin`: coefficient of I_C − 3 (Pa).", 0.0},
        {"c01", "`mooney_rivlin`: coefficient of II_C − 3 (Pa).", 0.0},
        {"kappa", "Coefficient κ of κ/2 (ln J)² (Pa; `mooney_rivlin`: bulk modulus "
                  "κ + 4c01 + 4(c10 + c01)/3; `ogden`: κ + 2G/3)."},
        {"mu1", "`ogden`: μ₁ of the first term (Pa; 0 leaves the term out)."},
        {"alpha1", "`ogden`: exponent α₁ of the first term (μ₁α₁ > 0)."},
        {"mu2", "`ogden`: μ₂ (Pa; 0 leaves the term out)."},
        {"alpha2", "`ogden`: α₂."},
        {"mu3", "`ogden`: μ₃ (Pa; 0 leaves the term out)."},
        {"alpha3", "`ogden`: α₃."},
        {"b", "`fung`: dimensionless stiffening rate b of exp(b (I_C − 3)) (0: Neo-Hookean).", 0.0},
        {"k1", "`holzapfel_gasser_ogden`: fibre stiffness k₁ (Pa).", 0.0},
        {"k2", "`holzapfel_gasser_ogden`: dimensionless fibre stiffening k₂.", 0.0},
        {"dispersion", "`holzapfel_gasser_ogden`: fibre dispersion κ (0: aligned, ⅓: isotropic).", 0.0,
         1.0 / 3.0},
        {"fibre_x", "`holzapfel_gasser_ogden`: x of the first fibre direction in the rest shape "
                    "(normalized per element)."},
        {"fibre_y", "`holzapfel_gasser_ogden`: y of the first fibre direction."},
        {"fibre_z", "`holzapfel_gasser_ogden`: z of the first fibre direction."},
        {"fibre2_x", "`holzapfel_gasser_ogden`: x of the second family's direction (all three 0: "
                     "one family)."},
        {"fibre2_y", "`holzapfel_gasser_ogden`: y of the second family's direction."},
        {"fibre2_z", "`holzapfel_gasser_ogden`: z of the second family's direction."},
        {"c10_1", "`captured`: c10 of example 1, a Mooney–Rivlin row (Pa; c01_k = 0: Neo-Hookean).", 0.0},
        {"c01_1", "`captured`: c01 of example 1 (Pa).", 0.0},
        {"kappa_1", "`captured`: κ of example 1 (Pa)."},
        {"strain_1", "`captured`: sample strain ‖E‖ of example 1 (examples' strains increase strictly).", 0.0},
        {"c10_2", "`captured`: c10 of example 2 (Pa; c10_k = c01_k = 0, the default for examples 2–3: "
                  "absent).", 0.0},
        {"c01_2", "`captured`: c01 of example 2 (Pa).", 0.0},
        {"kappa_2", "`captured`: κ of example 2 (Pa)."},
        {"strain_2", "`captured`: sample strain of example 2.", 0.0},
        {"c10_3", "`captured`: c10 of example 3 (Pa).", 0.0},
        {"c01_3", "`captured`: c01 of example 3 (Pa).", 0.0},
        {"kappa_3", "`captured`: κ of example 3 (Pa)."},
        {"strain_3", "`captured`: sample strain of example 3.", 0.0},
        {"strain_width", "`captured`: width r of the Gaussian weights in ‖E‖ (> 0).", 0.0},
    };
    return docs;
}

/// `parameters` of a material: every parameter name of every registered model.
Spec material_parameters_spec()
{
    Spec spec = Spec::object(
        "The model's own parameters by name (`sinew list`; each model's header gives its formula), "
        "each a number, an expression of the element centroid or {\"cell_data\": name}. They "
        "override the row the Lamé pair gives; without a Lamé pair every parameter of the model "
        "must be given here or in `parameter_file` (except those with a default: examples 2–3 of "
        "`captured`).");
    std::vector<std::string> names;
    for (const std::string& model : materials::available_materials())
        for (std::string_view name : materials::make_material(model)->parameter_names())
            if (std::find(names.begin(), names.end(), name) == names.end()) names.emplace_back(name);
    for (const std::string& name : names) {
        const auto doc = std::find_if(parameter_docs().begin(), parameter_docs().end(),
                                      [&](const ParameterDoc& d) { return name == d.name; });
        Spec field = Spec::scalar_field(doc != parameter_docs().end() ? doc->doc : "A model parameter.");
        if (doc != parameter_docs().end() && doc->minimum) field.minimum(*doc->minimum);
        if (doc != parameter_docs().end() && doc->maximum) field.maximum(*doc->maximum);
        spec.field(name, std::move(field));
    }
    return spec;
}

Spec vertex_selector(const std::string& doc)
{
    return selector_spec(doc + " Vertices are selected by their rest position.",
                         "Vertex indices (0-based).");
}

/// The built-in linear solvers and those an optional component provides (the list is the same
/// in every build, so the reference page is too).
std::vector<std::string> linear_solver_names()
{
    std::vector<std::string> names = optimization::available_linear_solvers();
    for (std::string& name : optimization::registrable_linear_solvers()) names.push_back(std::move(name));
    return names;
}

Spec build_scene_spec()
{
    const TimeSettings time_defaults;
    const OutputSettings output_defaults;
    const OutputSettings::Render render_defaults;
    const time_integration::IntegratorOptions integrator_defaults;
    const optimization::OptimizerSettings& solver = integrator_defaults.optimizer;
    const optimization::LineSearchSettings& ls = solver.line_search;
    const MaterialAssignment material_defaults;

    Spec mesh = Spec::object("The simulation mesh: a file or a generated box.")
        .field("file", Spec::string("Tet mesh file: MEDIT .mesh, Gmsh .msh (2.2, 4.1; ASCII or "
                                    "binary), TetGen .node/.ele. Relative to the scene file."))
        .field("box", Spec::object("A generated box of 6-tet cubes.")
                          .field("min", Spec::vec3("Minimum corner (m).").default_value(json::array({0, 0, 0})))
                          .field("max", Spec::vec3("Maximum corner (m).").required())
                          .field("cells", Spec::vec3("Cubes along x, y, z (integers ≥ 1).").required()))
        .field("scale", Spec::number("Uniform scale, applied first.").default_value(1.0).minimum(0, true))
        .field("rotate", Spec::object("Rotation about the origin, applied after scaling.")
                             .field("axis", Spec::vec3("Rotation axis.").required())
                             .field("degrees", Spec::number("Angle (degrees, right-handed).").required()))
        .field("translate", Spec::vec3("Translation, applied last (m).").default_value(json::array({0, 0, 0})))
        .field("corner_tets", Spec::boolean("Quadratic tets (VTK tetra10) become their corner tets; "
                                            "otherwise they are an error.").default_value(false))
        .field("region_array", Spec::string("VTK files: the integer cell array that holds the region tags "
                                            "(default: region, RegionId, gmsh:physical, CellEntityIds, "
                                            "MaterialIds or medit:ref, the first present)."))
        .field("tetrahedralize",
               Spec::object("Surface files (.obj, .off, .stl, .ply) are filled with tets by TetGen on load "
                            "(builds with SINEW_WITH_TETGEN) and cached.")
                   .field("max_radius_edge_ratio", Spec::number("Quality bound: circumradius / shortest edge "
                                                                "of each tet (≥ 1; 0: no refinement).")
                                                       .default_value(1.5).minimum(0))
                   .field("min_dihedral_degrees", Spec::number("Quality bound: smallest dihedral angle "
                                                               "(degrees; 0: none).").default_value(0.0)
                                                      .minimum(0).maximum(70))
                   .field("max_volume", Spec::number("Size bound: largest tet volume, in the file's units "
                                                     "cubed (0: none).").default_value(0.0).minimum(0))
                   .field("preserve_surface", Spec::boolean("Keep the surface triangles exactly (no "
                                                            "Steiner points on the boundary).").default_value(false))
                   .field("weld_tolerance", Spec::number("Vertices closer than this fraction of the "
                                                         "bounding-box diagonal are merged (STL stores "
                                                         "corners per triangle).").default_value(1e-7).minimum(0))
                   .field("cache", Spec::string("Folder for finished tetrahedralizations, relative to the "
                                                "scene file (\"\" disables the cache).")
                                       .default_value(".sinew-cache"))
                   .default_value(json::object()))
        .exactly_one_of({"file", "box"});

    std::vector<std::string> models = materials::available_materials();
    Spec material = Spec::object("A material model and its parameters over a set of elements. "
                                 "Later entries override earlier ones where they overlap; every "
                                 "element must end up with a material. Give one Lamé pair "
                                 "(`youngs_modulus` with `poisson_ratio`, or `mu` with `lambda`), "
                                 "which the model maps to its small-strain equivalent, and/or the "
                                 "model's own `parameters`. Every quantity may vary per element: an "
                                 "expression of the tet's rest centroid (x, y, z; muParser syntax, e.g. "
                                 "\"1e5 * (1 + 9 * (x^2 + y^2 < 0.01))\"), a cell array of the mesh file, "
                                 "or a column of `parameter_file`.")
        .field("model", Spec::string("Material model (`sinew list`).").required().choices(models))
        .field("youngs_modulus", Spec::scalar_field("Young's modulus E (Pa), with `poisson_ratio`.").minimum(0, true))
        .field("poisson_ratio", Spec::scalar_field("Poisson's ratio ν, with `youngs_modulus`.")
                                    .minimum(-1, true).maximum(0.5, true))
        .field("mu", Spec::scalar_field("Lamé shear modulus μ (Pa), with `lambda`.").minimum(0, true))
        .field("lambda", Spec::scalar_field("Lamé first parameter λ (Pa), with `mu`."))
        .field("parameters", material_parameters_spec())
        .field("parameter_file", Spec::string("Per-element values, relative to the scene file: a CSV file "
                                              "with a header row naming quantities (`youngs_modulus`, "
                                              "`poisson_ratio`, `mu`, `lambda`, `density` or the model's "
                                              "parameters) and one row per tet of the mesh, in its order; or "
                                              "a .vtu/.vtk whose cell arrays of those names are used. "
                                              "Its values replace the scene's for the same quantity."))
        .field("density", Spec::scalar_field("Mass density ρ (kg/m³).").default_value(material_defaults.density.value)
                              .minimum(0, true))
        .field("select", selector_spec("The elements this material applies to (by centroid, or by "
                                       "region).", "Element indices (0-based).")
                             .default_value(json{{"all", true}}));

    Spec fixed = Spec::object("Vertices held at their rest position (their DOFs are eliminated).")
        .field("select", vertex_selector("The fixed vertices.").required())
        .field("axes", Spec::string("Which coordinates are fixed.")
                           .choices({"xyz", "x", "y", "z", "xy", "xz", "yz"}).default_value("xyz"));

    Spec keyframe = Spec::object("Rigid motion of the selected vertices at one time, relative to "
                                 "their rest positions: x = c + R(X − c) + translation.")
        .field("time", Spec::number("Time (s).").required().minimum(0))
        .field("translation", Spec::vec3("Translation (m).").default_value(json::array({0, 0, 0})))
        .field("rotation_axis", Spec::vec3("Rotation axis (normalized on load).").default_value(json::array({0, 0, 1})))
        .field("rotation_degrees", Spec::number("Rotation angle about the axis (degrees).").default_value(0.0));
    Spec prescribed = Spec::object("Vertices moved along keyframes (linear interpolation between "
                                   "keyframes, the last one held). They are eliminated like fixed ones.")
        .field("select", vertex_selector("The moving vertices.").required())
        .field("center", Spec::vec3("Centre of rotation (m).").default_value(json::array({0, 0, 0})))
        .field("axes", Spec::string("Which coordinates follow the motion (the others stay free).")
                           .choices({"xyz", "x", "y", "z", "xy", "xz", "yz"}).default_value("xyz"))
        .field("keyframes", Spec::array("Keyframes in increasing time.", keyframe).required().min_items(1));

    Spec force = Spec::object("A constant force shared equally by the selected vertices.")
        .field("select", vertex_selector("The loaded vertices.").required())
        .field("force", Spec::vec3("Total force (N).").required());
    Spec spring = Spec::object("Zero-rest-length springs pulling each selected vertex to a target.")
        .field("select", vertex_selector("The vertices pulled.").required())
        .field("target", Spec::vec3("Target point (m), or offset from each vertex's rest position "
                                    "when `relative`.").required())
        .field("relative", Spec::boolean("Target is an offset from the rest position.").default_value(false))
        .field("stiffness", Spec::number("Stiffness per spring (N/m).").required().minimum(0, true))
        .field("keyframes", Spec::array("A scripted drag: the target (absolute, or an offset when `relative`) "
                                        "moves linearly through these, and stays at the last.",
                                        Spec::object("A target at a time.")
                                            .field("time", Spec::number("Time (s).").required().minimum(0))
                                            .field("target", Spec::vec3("Target (m).").required()))
                                .default_value(json::array()))
        .field("release_time", Spec::number("Release the springs at this time (s); omit to keep them.").minimum(0));

    Spec loads = Spec::object("External loads.")
        .field("gravity", Spec::vec3("Acceleration of gravity (m/s²).").default_value(json::array({0, -9.81, 0})))
        .field("forces", Spec::array("Nodal forces.", force).default_value(json::array()))
        .field("springs", Spec::array("Springs to targets.", spring).default_value(json::array()));

    Spec obstacle = Spec::object("A kinematic obstacle the body's surface vertices may not touch.")
        .field("plane", Spec::object("A half-space; the body stays on the side the normal points to.")
                            .field("point", Spec::vec3("A point on the plane (m).").required())
                            .field("normal", Spec::vec3("Normal, into the free side.").required()))
        .field("sphere", Spec::object("A solid ball.")
                             .field("center", Spec::vec3("Centre (m).").required())
                             .field("radius", Spec::number("Radius (m).").required().minimum(0, true)))
        .field("box", Spec::object("A solid axis-aligned box (before its motion).")
                          .field("min", Spec::vec3("Minimum corner (m).").required())
                          .field("max", Spec::vec3("Maximum corner (m).").required()))
        .field("mesh", Spec::object("A triangle surface: a surface mesh file, or a tet mesh file (its "
                                    "boundary). Relative to the scene file.")
                           .field("file", Spec::string("Mesh file.").required())
                           .field("scale", Spec::number("Uniform scale.").default_value(1.0).minimum(0, true)))
        .field("friction", Spec::number("Coulomb friction coefficient μ against this obstacle.")
                               .default_value(0.0).minimum(0))
        .field("center", Spec::vec3("Centre of rotation of the keyframes (m).").default_value(json::array({0, 0, 0})))
        .field("keyframes", Spec::array("Rigid motion (as for prescribed vertices); none: static.", keyframe)
                                .default_value(json::array()))
        .exactly_one_of({"plane", "sphere", "box", "mesh"});
    const ContactSettings contact_defaults;
    Spec contact = Spec::object("Barrier contact with kinematic obstacles (Incremental Potential Contact): "
                                "no iterate ever touches an obstacle.")
        .field("obstacles", Spec::array("Obstacles.", obstacle).default_value(json::array()))
        .field("dhat", Spec::number("Activation distance d̂ of the barrier, as a fraction of the body's "
                                    "bounding-box diagonal.").default_value(contact_defaults.dhat).minimum(0, true).maximum(1))
        .field("barrier_stiffness", Spec::number("Barrier stiffness κ (N/m); 0 chooses it from the scene's scale "
                                                 "and adapts it (docs/contact.md).")
                                        .default_value(contact_defaults.barrier_stiffness).minimum(0))
        .field("epsilon_v", Spec::number("Friction: tangential speed below which contact sticks (m/s).")
                                .default_value(contact_defaults.epsilon_v).minimum(0, true));

    Spec time = Spec::object("Time stepping.")
        .field("integrator", Spec::string("Time integrator.")
                                 .choices(time_integration::available_integrators())
                                 .default_value(time_defaults.integrator))
        .field("dt", Spec::number("Time step h (s).").default_value(time_defaults.dt).minimum(0, true))
        .field("duration", Spec::number("Simulated time (s).").default_value(time_defaults.duration).minimum(0, true))
        .field("frame_dt", Spec::number("Time between output frames (s), a multiple of `dt`; 0 "
                                        "writes every step.").default_value(0.0).minimum(0))
        .field("mass", Spec::string("Mass matrix.").choices({"lumped", "consistent"}).default_value("lumped"))
        .field("newmark", Spec::object("Parameters of the `newmark` integrator (¼, ½: the trapezoidal rule, "
                                       "second order, energy-conserving on linear bodies; γ > ½ damps).")
                              .field("beta", Spec::number("β").default_value(integrator_defaults.newmark_beta).minimum(0, true))
                              .field("gamma", Spec::number("γ").default_value(integrator_defaults.newmark_gamma).minimum(0, true))
                              .default_value(json::object()))
        .field("max_splits", Spec::integer("A step that fails is redone as two half steps, recursively, at most "
                                           "this many times (down to dt/2^max_splits); 0 never splits.")
                                 .default_value(time_defaults.max_splits).minimum(0).maximum(20))
        .field("split_above_iterations", Spec::integer("Also split steps that need more Newton iterations than "
                                                       "this (0: only failed steps).")
                                             .default_value(time_defaults.split_above_iterations).minimum(0))
        .field("error_tolerance", Spec::number("Second-order schemes (bdf2, newmark): also split steps whose local "
                                               "error estimate (RMS position error over the body size) exceeds "
                                               "this; 0 turns error control off.")
                                      .default_value(time_defaults.error_tolerance).minimum(0))
        .field("on_not_converged", Spec::string("A step whose solve has not converged even at the deepest split: "
                                                "`stop` ends the run (exit status 3) naming the step and its worst "
                                                "elements, with a checkpoint of the last good state; `continue` keeps "
                                                "the last iterate, warns and goes on.")
                                       .choices({"stop", "continue"})
                                       .default_value(time_defaults.on_not_converged))
        .field("max_wall_seconds", Spec::number("Wall-clock budget of the run (s): past it the run stops after the "
                                                "current step with a checkpoint to resume from (exit status 4); "
                                                "0: none.")
                                       .default_value(time_defaults.max_wall_seconds).minimum(0));

    Spec line_search = Spec::object("Backtracking line search: α = α_max, accept when "
                                    "E(x + αd) ≤ E(x) + c·α·dᵀg, else α ← p·α until α < α_min.")
        .field("alpha_max", Spec::number("Initial step length α_max.").default_value(ls.alpha_max).minimum(0, true))
        .field("sufficient_decrease", Spec::number("Armijo constant c.").default_value(ls.sufficient_decrease)
                                          .minimum(0, true).maximum(1, true))
        .field("shrink", Spec::number("Backtracking factor p.").default_value(ls.shrink).minimum(0, true).maximum(1, true))
        .field("alpha_min", Spec::number("Smallest step before the search fails.").default_value(ls.alpha_min).minimum(0, true))
        .field("roundoff_factor", Spec::number("Energy changes below this × machine ε × |E| are round-off; "
                                               "such steps are judged on the gradient (docs/solver.md).")
                                      .default_value(ls.roundoff_factor).minimum(0));

    Spec solver_spec = Spec::object("The optimizer that solves each implicit step (docs/solver.md).")
        .field("method", Spec::string("Descent direction.").choices({"newton", "gradient_descent"}).default_value("newton"))
        .field("tolerance", Spec::number("Converged when the dimensionless residual (the RMS position "
                                         "correction the gradient implies, over the body size) is below this.")
                                .default_value(solver.tolerance).minimum(0, true))
        .field("relative_tolerance", Spec::number("Or below this fraction of the step's initial residual.")
                                         .default_value(solver.relative_tolerance).minimum(0).maximum(1, true))
        .field("max_iterations", Spec::integer("Iteration cap per step.").default_value(solver.max_iterations).minimum(1))
        .field("linear_solver", Spec::string("Sparse solver for Newton directions: supernodal Cholesky "
                                             "(`cholmod`), Eigen's simplicial LDLᵀ (`eigen_ldlt`), conjugate "
                                             "gradients with block Jacobi (`pcg`), `auto` (by size), or PETSc's "
                                             "KSP on the distributed path (`petsc`, builds with PETSc; "
                                             "docs/distributed.md).")
                                    .choices(linear_solver_names())
                                    .default_value(solver.linear_solver))
        .field("reuse_factorization", Spec::boolean("Direct solvers: solve with CG preconditioned by the last "
                                                    "factorization, factorizing anew only when CG needs more than "
                                                    "`reuse_max_cg_iterations`. The distributed path (`petsc`): keep "
                                                    "an earlier matrix's preconditioner while CG needs at most 1.5× "
                                                    "the iterations of a fresh one (docs/distributed.md).")
                                        .default_value(solver.reuse_factorization))
        .field("reuse_max_cg_iterations", Spec::integer("CG iterations allowed before a reused factorization is "
                                                        "replaced.").default_value(solver.reuse_max_cg_iterations).minimum(1))
        .field("forcing_max", Spec::number("Inexact Newton: CG stops at ‖Hd + g‖ ≤ η‖g‖, η = min(forcing_max, "
                                           "√(r/r₀)).").default_value(solver.forcing_max).minimum(0, true).maximum(1, true))
        .field("cg_max_iterations", Spec::integer("`pcg`: CG iteration cap per Newton direction.")
                                        .default_value(solver.cg_max_iterations).minimum(1))
        .field("psd_projection", Spec::string("How each element's ∂²ψ/∂F² is made positive semi-definite "
                                              "(negative eigenvalues clamped to 0, or replaced by their absolute value).")
                                     .choices({"clamp", "abs", "none"}).default_value("clamp"))
        .field("project_on_demand", Spec::boolean("Use the exact Hessian while it is positive definite (quadratic "
                                                  "convergence) and project only the iterations where it is not; "
                                                  "false projects every iteration.").default_value(true))
        .field("initial_guess", Spec::string("Backward Euler's first iterate: the previous velocity or zero.")
                                    .choices({"previous", "zero"}).default_value(integrator_defaults.initial_guess))
        .field("load_increments", Spec::integer("Quasi-static: ramp the loads of the first solve in this many steps.")
                                      .default_value(integrator_defaults.load_increments).minimum(1))
        .field("petsc_options", Spec::string("`petsc`: PETSc options for the Newton direction's KSP, as on "
                                             "a command line (e.g. `-ksp_type cg -pc_type hypre`); the command "
                                             "line's --petsc-options come after and win (docs/distributed.md).")
                                    .default_value(""))
        .field("partitioner", Spec::string("Distributed path: how the elements are spread over the ranks: recursive "
                                           "coordinate bisection of their centroids (`rcb`), or a partition "
                                           "of the elements' face-adjacency graph: PETSc's MatPartitioning "
                                           "(`petsc`: PT-Scotch where PETSc has it, `-mat_partitioning_type` "
                                           "in `petsc_options` picks another) or METIS's k-way partitioning "
                                           "(`metis`, in builds with METIS). Serial runs have no partition "
                                           "(docs/distributed.md).")
                                   .choices({"rcb", "petsc", "metis"})
                                   .default_value("rcb"))
        .field("line_search", line_search.default_value(json::object()));

    Spec output = Spec::object("What is written, and where.")
        .field("directory", Spec::string("Output folder (relative to the working directory; `sinew run "
                                         "-o` overrides it).").default_value(output_defaults.directory.string()))
        .field("vtu", Spec::boolean("Per-frame .vtu files and a .pvd series for ParaView.").default_value(output_defaults.vtu))
        .field("obj", Spec::boolean("Per-frame boundary surface .obj files (Blender).").default_value(output_defaults.obj))
        .field("stats", Spec::boolean("Per-step stats (stats.csv) and a run summary (summary.json).")
                            .default_value(output_defaults.stats))
        .field("msh", Spec::boolean("Per-frame Gmsh .msh (2.2) of the deformed mesh.").default_value(output_defaults.msh))
        .field("medit", Spec::boolean("Per-frame MEDIT .mesh of the deformed mesh.").default_value(output_defaults.medit))
        .field("pc2", Spec::boolean("Blender point caches of the OBJ sequences (surface.pc2, and display.pc2 "
                                    "with `display`), for the Mesh Cache modifier.").default_value(output_defaults.pc2))
        .field("display", Spec::string("An embedded display surface (.obj, .off, .stl, .ply), relative to the "
                                       "scene file: each vertex follows the tet that contains it (barycentric "
                                       "coordinates; the nearest tet for vertices outside), written per frame as "
                                       "display_NNNNN.obj."))
        .field("checkpoint_every", Spec::integer("Write a checkpoint (checkpoint.bin, for `sinew run --resume`) "
                                                 "every this many frames; 0: only when interrupted (SIGINT, SIGTERM).")
                                       .default_value(output_defaults.checkpoint_every).minimum(0))
        .field("distributed_frames", Spec::string("How the .vtu frames are written under `mpirun`: `gather` (rank 0 "
                                                  "writes each frame whole, frame_NNNNN.vtu) or `pieces` (each rank "
                                                  "writes its own elements as frame_NNNNN/piece_RRRR.vtu with a "
                                                  "`rank` and an `element_id` cell array, rank 0 a frame_NNNNN.pvtu "
                                                  "naming them, listed in frames.pvd; one piece on one process). "
                                                  "Other outputs stay whole, on rank 0 (docs/distributed.md).")
                                       .choices({"gather", "pieces"})
                                       .default_value(output_defaults.distributed_frames))
        .field("render", Spec::object("Render PNG frames of the surface as the run goes (as `sinew run "
                                      "--render`; headless OpenGL). The camera frames the first frame; "
                                      "`sinew render` afterwards frames the whole run.")
                             .field("field", Spec::string("The field that colours the surface.")
                                                 .choices({"displacement", "energy_density", "J", "region"})
                                                 .default_value(render_defaults.field))
                             .field("width", Spec::integer("Image width in pixels.")
                                                 .default_value(render_defaults.width).minimum(16).maximum(8192))
                             .field("height", Spec::integer("Image height in pixels.")
                                                  .default_value(render_defaults.height).minimum(16).maximum(8192))
                             .field("directory", Spec::string("Folder of the frame_NNNNN.png images, relative to "
                                                              "the output folder.")
                                                     .default_value(render_defaults.directory.string()))
                             .field("video", Spec::string("Also encode the frames as this MP4 (relative to the "
                                                          "output folder) when the run ends, with ffmpeg (a "
                                                          "warning without it); \"\": no video.")
                                                 .default_value(render_defaults.video.string())));

    const FitSettings fit_defaults;
    Spec fit = Spec::object("How `sinew fit` parametrizes the Young's moduli it fits to probe measurements "
                            "(docs/fitting.md); its command-line options override these. Other commands ignore it.")
        .field("parameters", Spec::string("One modulus per material entry, one for the whole body, or one per tet "
                                          "(with a smoothness term).")
                                 .choices({"per_region", "homogeneous", "per_element"})
                                 .default_value(fit_defaults.parameters))
        .field("elements_of", Spec::array("`per_element`: the material entries (indices into `materials`) whose tets "
                                           "get one modulus each; the others keep one each. Empty: all.",
                                           Spec::integer("A material index.").minimum(0))
                                  .default_value(json::array()))
        .field("smoothness", Spec::number("`per_element`: weight β of the smoothness term β/2 ⟨|L∇log E|²⟩ "
                                          "(L the bounding-box diagonal, ⟨⟩ the volume mean).")
                                 .default_value(fit_defaults.smoothness).minimum(0))
        .field("prior", Spec::number("`per_element`: weight α of the term α/2 ⟨(log E − log E₀)²⟩ pulling toward "
                                     "the scene's moduli E₀.")
                            .default_value(fit_defaults.prior).minimum(0))
        .field("max_parameters", Spec::integer("`per_element`: the most parameters fitted (dense p×p Gauss–Newton "
                                               "matrices: 8p² bytes each, ~p³/3 flops per iteration).")
                                     .default_value(fit_defaults.max_parameters).minimum(1))
        .field("poisson_ratio", Spec::boolean("Also fit one Poisson's ratio ν shared by the fitted materials "
                                              "(from their tet-weighted mean), with any `parameters`.")
                                    .default_value(fit_defaults.poisson_ratio));

    return Spec::object("A Sinew scene.")
        .field("name", Spec::string("A short name for the scene.").default_value("scene"))
        .field("description", Spec::string("Free text for people reading the scene."))
        .field("mesh", mesh.required())
        .field("materials", Spec::array("Materials, applied in order.", material).required().min_items(1))
        .field("fixed", Spec::array("Fixed vertices.", fixed).default_value(json::array()))
        .field("prescribed", Spec::array("Vertices with prescribed motion.", prescribed).default_value(json::array()))
        .field("loads", loads.default_value(json::object()))
        .field("contact", contact.default_value(json::object()))
        .field("time", time.default_value(json::object()))
        .field("damping", Spec::object("Rayleigh damping, a force −(αM + βK)v with K the stiffness at the "
                                       "start of each step, as a dissipation term of the implicit schemes' "
                                       "step objective (docs/solver.md).")
                              .field("mass", Spec::number("Mass-proportional coefficient α (1/s).")
                                                 .default_value(0.0).minimum(0))
                              .field("stiffness", Spec::number("Stiffness-proportional coefficient β (s).")
                                                      .default_value(0.0).minimum(0))
                              .default_value(json::object()))
        .field("solver", solver_spec.default_value(json::object()))
        .field("output", output.default_value(json::object()))
        .field("fit", fit.default_value(json::object()))
        .field("threads", Spec::integer("Threads for element loops and OpenBLAS (0: all cores). Sinew's "
                                        "loops give the same bits for any count; CHOLMOD's supernodal "
                                        "factorizations may differ in the last bits with OpenBLAS's.")
                              .default_value(0).minimum(0));
}

}  // namespace

const Spec& scene_spec()
{
    static const Spec spec = build_scene_spec();
    return spec;
}

std::string scene_reference_markdown()
{
    std::string intro =
        "Generated from the scene spec by `sinew docs scene`; do not edit by hand.\n\n"
        "A scene is a JSON object. Unknown keys, wrong types and out-of-range values are errors "
        "that name the JSON path (e.g. `/materials/0/poisson_ratio`). Keys with a default may be "
        "left out. Paths below use `[i]` for list entries.\n";
    return scene_spec().markdown("Scene file reference", intro);
}

}  // namespace sinew::scene
