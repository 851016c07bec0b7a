#include <sinew/scene/load_scene.hpp>

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <sinew/common/error.hpp>
#include <sinew/common/resources.hpp>
#include <sinew/scene/json_reader.hpp>
#include <sinew/scene/scene_spec.hpp>
#include <sinew/scene/spatial_expression.hpp>

namespace sinew::scene {
namespace {

using nlohmann::json;

Vec3 to_vec3(const json& j) { return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()}; }

Selector to_selector(const json& j, const std::string& path)
{
    Selector s;
    s.json_path = path;
    if (j.contains("all")) {
        if (!j["all"].get<bool>()) throw SceneError(path + "/all", "must be true (leave the selector out to select nothing)");
        s.kind = Selector::Kind::ALL;
    } else if (j.contains("box")) {
        s.kind = Selector::Kind::BOX;
        s.a = to_vec3(j["box"]["min"]);
        s.b = to_vec3(j["box"]["max"]);
        if ((s.b - s.a).minCoeff() < 0) throw SceneError(path + "/box", "max must be ≥ min in every coordinate");
    } else if (j.contains("sphere")) {
        s.kind = Selector::Kind::SPHERE;
        s.a = to_vec3(j["sphere"]["center"]);
        s.radius = j["sphere"]["radius"].get<double>();
    } else if (j.contains("half_space")) {
        s.kind = Selector::Kind::HALF_SPACE;
        s.a = to_vec3(j["half_space"]["point"]);
        s.b = to_vec3(j["half_space"]["normal"]);
        if (!(s.b.norm() > 0)) throw SceneError(path + "/half_space/normal", "must not be zero");
        s.b.normalize();
    } else if (j.contains("side")) {
        s.kind = Selector::Kind::SIDE;
        const std::string side = j["side"].get<std::string>();
        s.axis = side[0] - 'x';
        s.max_side = side.substr(2) == "max";
    } else if (j.contains("regions")) {
        s.kind = Selector::Kind::REGIONS;
        for (const json& r : j["regions"]) {
            if (r.is_string())
                s.region_names.push_back(r.get<std::string>());
            else
                s.region_tags.push_back(r.get<int>());
        }
    } else {
        s.kind = Selector::Kind::INDICES;
        s.indices = j["indices"].get<std::vector<int>>();
    }
    s.tolerance = j["tolerance"].get<double>();
    return s;
}

/// A per-element quantity (Spec::scalar_field); an expression is parsed here so that its
/// syntax errors name their JSON path.
ScalarField to_scalar_field(const json& j, const std::string& path)
{
    ScalarField field;
    field.json_path = path;
    if (j.is_number()) {
        field.value = j.get<double>();
    } else if (j.is_string()) {
        field.kind = ScalarField::Kind::EXPRESSION;
        field.text = j.get<std::string>();
        try {
            (void)SpatialExpression(field.text);
        } catch (const Error& e) {
            throw SceneError(path, e.what());
        }
    } else {
        field.kind = ScalarField::Kind::CELL_DATA;
        field.text = j["cell_data"].get<std::string>();
    }
    return field;
}

/// Rigid-motion keyframes, checked: non-zero axes (normalized), increasing times.
std::vector<Keyframe> to_keyframes(const json& list, const std::string& path)
{
    std::vector<Keyframe> keyframes;
    for (std::size_t k = 0; k < list.size(); ++k) {
        const json& kf = list[k];
        Keyframe key;
        key.time = kf["time"].get<double>();
        key.translation = to_vec3(kf["translation"]);
        key.rotation_axis = to_vec3(kf["rotation_axis"]);
        key.rotation_degrees = kf["rotation_degrees"].get<double>();
        const std::string kpath = path + "/" + std::to_string(k);
        if (!(key.rotation_axis.norm() > 0)) throw SceneError(kpath + "/rotation_axis", "must not be zero");
        key.rotation_axis.normalize();
        if (!keyframes.empty() && !(key.time > keyframes.back().time))
            throw SceneError(kpath + "/time", "keyframe times must increase");
        keyframes.push_back(key);
    }
    return keyframes;
}

materials::PsdProjection to_projection(const std::string& name)
{
    if (name == "none") return materials::PsdProjection::NONE;
    if (name == "abs") return materials::PsdProjection::ABS;
    return materials::PsdProjection::CLAMP;
}

Scene convert(const json& j, const std::filesystem::path& source)
{
    Scene scene;
    scene.source = source;
    scene.name = j["name"].get<std::string>();
    const std::filesystem::path base = source.empty() ? std::filesystem::path() : source.parent_path();

    const json& mesh = j["mesh"];
    if (mesh.contains("file")) {
        const std::filesystem::path file = mesh["file"].get<std::string>();
        scene.mesh.file = file.is_absolute() ? file : base / file;
    } else {
        BoxMesh box;
        box.min_corner = to_vec3(mesh["box"]["min"]);
        box.max_corner = to_vec3(mesh["box"]["max"]);
        const json& cells = mesh["box"]["cells"];
        for (int i = 0; i < 3; ++i) {
            const double c = cells[i].get<double>();
            if (c < 1 || c != std::floor(c) || c > 1e4)
                throw SceneError("/mesh/box/cells/" + std::to_string(i), "must be an integer in [1, 10000]");
            box.cells[i] = static_cast<int>(c);
        }
        if ((box.max_corner - box.min_corner).minCoeff() <= 0)
            throw SceneError("/mesh/box", "max must exceed min in every coordinate");
        const double tets = 6.0 * box.cells.cast<double>().prod();
        if (tets > 2e8)
            throw SceneError("/mesh/box/cells", fmt::format("{:.3g} tets is more than this build handles "
                                                            "(2e8; about {:.0f} GB of memory)", tets, tets * 1.5e-6));
        // About 1.5 kB per tet for a run with a direct solver (bench/: peak memory per tet).
        try {
            check_memory(1.5e3 * tets, fmt::format("a box of {:.3g} tets", tets), "use fewer cells");
        } catch (const Error& e) {
            throw SceneError("/mesh/box/cells", e.what());
        }
        scene.mesh.box = box;
    }
    scene.mesh.scale = mesh["scale"].get<double>();
    if (mesh.contains("rotate")) {
        scene.mesh.rotation_axis = to_vec3(mesh["rotate"]["axis"]);
        if (!(scene.mesh.rotation_axis.norm() > 0)) throw SceneError("/mesh/rotate/axis", "must not be zero");
        scene.mesh.rotation_axis.normalize();
        scene.mesh.rotation_degrees = mesh["rotate"]["degrees"].get<double>();
    }
    scene.mesh.translate = to_vec3(mesh["translate"]);
    scene.mesh.corner_tets = mesh["corner_tets"].get<bool>();
    if (mesh.contains("region_array")) scene.mesh.region_array = mesh["region_array"].get<std::string>();
    {
        const json& t = mesh["tetrahedralize"];
        MeshSource::Tetrahedralize& out = scene.mesh.tetrahedralize;
        out.max_radius_edge_ratio = t["max_radius_edge_ratio"].get<double>();
        if (out.max_radius_edge_ratio != 0 && out.max_radius_edge_ratio < 1)
            throw SceneError("/mesh/tetrahedralize/max_radius_edge_ratio", "must be ≥ 1, or 0 for no refinement");
        out.min_dihedral_degrees = t["min_dihedral_degrees"].get<double>();
        out.max_volume = t["max_volume"].get<double>();
        out.preserve_surface = t["preserve_surface"].get<bool>();
        out.weld_tolerance = t["weld_tolerance"].get<double>();
        const std::filesystem::path cache = t["cache"].get<std::string>();
        if (!cache.empty()) out.cache_directory = cache.is_absolute() ? cache : base / cache;
    }

    for (std::size_t i = 0; i < j["materials"].size(); ++i) {
        const json& m = j["materials"][i];
        const std::string path = "/materials/" + std::to_string(i);
        MaterialAssignment a;
        a.json_path = path;
        a.model = m["model"].get<std::string>();
        const bool young = m.contains("youngs_modulus") || m.contains("poisson_ratio");
        const bool lame = m.contains("mu") || m.contains("lambda");
        if (young && lame)
            throw SceneError(path, "give one Lamé pair: youngs_modulus with poisson_ratio, or mu with lambda, "
                                   "not both");
        // A parameter file may complete a pair (the model checks once it is read).
        for (const auto& [first, second] : {std::pair{"youngs_modulus", "poisson_ratio"}, std::pair{"mu", "lambda"}})
            if (m.contains(first) != m.contains(second) && !m.contains("parameter_file"))
                throw SceneError(path, fmt::format("'{}' needs '{}' beside it", m.contains(first) ? first : second,
                                                   m.contains(first) ? second : first));
        const auto optional_field = [&](const char* key) -> std::optional<ScalarField> {
            if (!m.contains(key)) return std::nullopt;
            return to_scalar_field(m[key], path + "/" + key);
        };
        a.youngs_modulus = optional_field("youngs_modulus");
        a.poisson_ratio = optional_field("poisson_ratio");
        a.mu = optional_field("mu");
        a.lambda = optional_field("lambda");
        if (m.contains("parameters")) {
            const auto material = materials::make_material(a.model);
            const auto names = material->parameter_names();
            for (auto it = m["parameters"].begin(); it != m["parameters"].end(); ++it) {
                const std::string parameter_path = path + "/parameters/" + it.key();
                if (std::find(names.begin(), names.end(), it.key()) == names.end())
                    throw SceneError(parameter_path, fmt::format("'{}' is not a parameter of {}; its parameters: {}",
                                                                 it.key(), a.model, fmt::join(names, ", ")));
                a.parameters.emplace_back(it.key(), to_scalar_field(it.value(), parameter_path));
            }
        }
        if (m.contains("parameter_file")) {
            const std::filesystem::path file = m["parameter_file"].get<std::string>();
            a.parameter_file = file.is_absolute() ? file : base / file;
        }
        a.density = to_scalar_field(m["density"], path + "/density");
        a.elements = to_selector(m["select"], path + "/select");
        scene.materials.push_back(std::move(a));
    }

    for (std::size_t i = 0; i < j["fixed"].size(); ++i) {
        const json& f = j["fixed"][i];
        FixedCondition c;
        c.vertices = to_selector(f["select"], "/fixed/" + std::to_string(i) + "/select");
        const std::string axes = f["axes"].get<std::string>();
        for (int a = 0; a < 3; ++a) c.axes[a] = axes.find(char('x' + a)) != std::string::npos;
        scene.fixed.push_back(std::move(c));
    }

    for (std::size_t i = 0; i < j["prescribed"].size(); ++i) {
        const json& p = j["prescribed"][i];
        const std::string path = "/prescribed/" + std::to_string(i);
        PrescribedMotion motion;
        motion.json_path = path;
        motion.vertices = to_selector(p["select"], path + "/select");
        motion.center = to_vec3(p["center"]);
        const std::string axes = p["axes"].get<std::string>();
        for (int a = 0; a < 3; ++a) motion.axes[a] = axes.find(char('x' + a)) != std::string::npos;
        motion.keyframes = to_keyframes(p["keyframes"], path + "/keyframes");
        scene.prescribed.push_back(std::move(motion));
    }

    const json& loads = j["loads"];
    scene.gravity = to_vec3(loads["gravity"]);
    for (std::size_t i = 0; i < loads["forces"].size(); ++i) {
        const json& f = loads["forces"][i];
        scene.forces.push_back({to_selector(f["select"], "/loads/forces/" + std::to_string(i) + "/select"),
                                to_vec3(f["force"])});
    }
    for (std::size_t i = 0; i < loads["springs"].size(); ++i) {
        const json& s = loads["springs"][i];
        Spring spring;
        spring.vertices = to_selector(s["select"], "/loads/springs/" + std::to_string(i) + "/select");
        spring.target = to_vec3(s["target"]);
        spring.relative = s["relative"].get<bool>();
        spring.stiffness = s["stiffness"].get<double>();
        const std::string spath = "/loads/springs/" + std::to_string(i);
        for (std::size_t k = 0; k < s["keyframes"].size(); ++k) {
            TargetKeyframe key{s["keyframes"][k]["time"].get<double>(), to_vec3(s["keyframes"][k]["target"])};
            if (!spring.keyframes.empty() && !(key.time > spring.keyframes.back().time))
                throw SceneError(spath + "/keyframes/" + std::to_string(k) + "/time", "keyframe times must increase");
            spring.keyframes.push_back(key);
        }
        if (s.contains("release_time")) spring.release_time = s["release_time"].get<double>();
        scene.springs.push_back(std::move(spring));
    }

    const json& contact = j["contact"];
    scene.contact.dhat = contact["dhat"].get<double>();
    scene.contact.barrier_stiffness = contact["barrier_stiffness"].get<double>();
    scene.contact.epsilon_v = contact["epsilon_v"].get<double>();
    for (std::size_t i = 0; i < contact["obstacles"].size(); ++i) {
        const json& o = contact["obstacles"][i];
        const std::string path = "/contact/obstacles/" + std::to_string(i);
        ObstacleSpec spec;
        spec.json_path = path;
        if (o.contains("plane")) {
            spec.kind = ObstacleSpec::Kind::PLANE;
            spec.a = to_vec3(o["plane"]["point"]);
            spec.b = to_vec3(o["plane"]["normal"]);
            if (!(spec.b.norm() > 0)) throw SceneError(path + "/plane/normal", "must not be zero");
        } else if (o.contains("sphere")) {
            spec.kind = ObstacleSpec::Kind::SPHERE;
            spec.a = to_vec3(o["sphere"]["center"]);
            spec.radius = o["sphere"]["radius"].get<double>();
        } else if (o.contains("box")) {
            spec.kind = ObstacleSpec::Kind::BOX;
            spec.a = to_vec3(o["box"]["min"]);
            spec.b = to_vec3(o["box"]["max"]);
            if ((spec.b - spec.a).minCoeff() <= 0) throw SceneError(path + "/box", "max must exceed min in every coordinate");
        } else {
            spec.kind = ObstacleSpec::Kind::MESH;
            const std::filesystem::path file = o["mesh"]["file"].get<std::string>();
            spec.file = file.is_absolute() ? file : base / file;
            spec.scale = o["mesh"]["scale"].get<double>();
        }
        spec.friction = o["friction"].get<double>();
        spec.center = to_vec3(o["center"]);
        spec.keyframes = to_keyframes(o["keyframes"], path + "/keyframes");
        scene.contact.obstacles.push_back(std::move(spec));
    }

    const json& time = j["time"];
    scene.time.integrator = time["integrator"].get<std::string>();
    scene.time.dt = time["dt"].get<double>();
    scene.time.duration = time["duration"].get<double>();
    scene.time.frame_dt = time["frame_dt"].get<double>();
    scene.time.max_splits = time["max_splits"].get<int>();
    scene.time.split_above_iterations = time["split_above_iterations"].get<int>();
    scene.time.on_not_converged = time["on_not_converged"].get<std::string>();
    scene.time.max_wall_seconds = time["max_wall_seconds"].get<double>();
    scene.time.error_tolerance = time["error_tolerance"].get<double>();
    scene.integrator_options.newmark_beta = time["newmark"]["beta"].get<double>();
    scene.integrator_options.newmark_gamma = time["newmark"]["gamma"].get<double>();
    scene.time.mass = time["mass"].get<std::string>() == "consistent" ? fem::MassLumping::CONSISTENT
                                                                       : fem::MassLumping::LUMPED;
    if (scene.time.frame_dt > 0) {
        const double ratio = scene.time.frame_dt / scene.time.dt;
        if (ratio < 1 - 1e-9 || std::abs(ratio - std::round(ratio)) > 1e-6 * ratio)
            throw SceneError("/time/frame_dt", fmt::format("must be a whole multiple of dt = {} (got {})",
                                                           scene.time.dt, scene.time.frame_dt));
    }
    if (scene.time.dt > scene.time.duration * (1 + 1e-9))
        throw SceneError("/time/dt", fmt::format("dt = {} is longer than the duration {}", scene.time.dt,
                                                 scene.time.duration));
    {
        const double steps = scene.time.duration / scene.time.dt;
        if (std::abs(steps - std::round(steps)) > 1e-6 * steps)
            throw SceneError("/time/duration", fmt::format("must be a whole multiple of dt = {} (got {}, {:.4g} steps)",
                                                           scene.time.dt, scene.time.duration, steps));
    }
    if (scene.time.duration / scene.time.dt > 1e8)
        throw SceneError("/time/dt", fmt::format("duration / dt = {:.3g} steps is more than 10⁸",
                                                 scene.time.duration / scene.time.dt));

    scene.damping.mass = j["damping"]["mass"].get<double>();
    scene.damping.stiffness = j["damping"]["stiffness"].get<double>();
    if ((scene.damping.mass > 0 || scene.damping.stiffness > 0) &&
        (scene.time.integrator == "quasi_static" || scene.time.integrator == "forward_euler" ||
         scene.time.integrator == "symplectic_euler"))
        throw SceneError("/damping", fmt::format("Rayleigh damping is a term of the implicit schemes' step objective "
                                                 "(backward_euler, bdf2, newmark, implicit_midpoint), not of {}",
                                                 scene.time.integrator));

    const json& solver = j["solver"];
    optimization::OptimizerSettings& o = scene.integrator_options.optimizer;
    o.method = solver["method"].get<std::string>() == "gradient_descent"
                   ? optimization::DescentMethod::GRADIENT_DESCENT
                   : optimization::DescentMethod::NEWTON;
    o.tolerance = solver["tolerance"].get<double>();
    o.relative_tolerance = solver["relative_tolerance"].get<double>();
    o.max_iterations = solver["max_iterations"].get<int>();
    o.linear_solver = solver["linear_solver"].get<std::string>();
    o.reuse_factorization = solver["reuse_factorization"].get<bool>();
    o.reuse_max_cg_iterations = solver["reuse_max_cg_iterations"].get<int>();
    o.forcing_max = solver["forcing_max"].get<double>();
    o.cg_max_iterations = solver["cg_max_iterations"].get<int>();
    const json& ls = solver["line_search"];
    o.line_search.alpha_max = ls["alpha_max"].get<double>();
    o.line_search.sufficient_decrease = ls["sufficient_decrease"].get<double>();
    o.line_search.shrink = ls["shrink"].get<double>();
    o.line_search.alpha_min = ls["alpha_min"].get<double>();
    o.line_search.roundoff_factor = ls["roundoff_factor"].get<double>();
    if (!(o.line_search.alpha_min < o.line_search.alpha_max))
        throw SceneError("/solver/line_search/alpha_min", "must be smaller than alpha_max");
    scene.integrator_options.initial_guess = solver["initial_guess"].get<std::string>();
    scene.integrator_options.load_increments = solver["load_increments"].get<int>();
    scene.projection = to_projection(solver["psd_projection"].get<std::string>());
    scene.project_on_demand = solver["project_on_demand"].get<bool>();
    scene.petsc_options = solver["petsc_options"].get<std::string>();
    scene.partitioner = solver["partitioner"].get<std::string>();

    const json& output = j["output"];
    scene.output.directory = output["directory"].get<std::string>();
    scene.output.vtu = output["vtu"].get<bool>();
    scene.output.obj = output["obj"].get<bool>();
    scene.output.stats = output["stats"].get<bool>();
    scene.output.msh = output["msh"].get<bool>();
    scene.output.medit = output["medit"].get<bool>();
    scene.output.pc2 = output["pc2"].get<bool>();
    if (output.contains("display")) {
        const std::filesystem::path display = output["display"].get<std::string>();
        scene.output.display = display.is_absolute() ? display : base / display;
    }
    scene.output.checkpoint_every = output["checkpoint_every"].get<int>();
    scene.output.distributed_frames = output["distributed_frames"].get<std::string>();
    if (output.contains("render")) {
        const json& render = output["render"];
        OutputSettings::Render settings;
        settings.field = render.value("field", settings.field);
        settings.width = render.value("width", settings.width);
        settings.height = render.value("height", settings.height);
        settings.directory = render.value("directory", settings.directory.string());
        settings.video = render.value("video", settings.video.string());
        scene.output.render = settings;
    }
    if (scene.output.distributed_frames == "pieces" && !scene.output.vtu)
        throw SceneError("/output/distributed_frames", "\"pieces\" splits the .vtu frames, and output.vtu is false: "
                                                       "set output.vtu to true or leave distributed_frames out");
    const json& fit = j["fit"];
    scene.fit.parameters = fit["parameters"].get<std::string>();
    scene.fit.elements_of = fit["elements_of"].get<std::vector<int>>();
    for (std::size_t k = 0; k < scene.fit.elements_of.size(); ++k)
        if (scene.fit.elements_of[k] >= static_cast<int>(scene.materials.size()))
            throw SceneError(fmt::format("/fit/elements_of/{}", k),
                             fmt::format("material {} does not exist (the scene has {})", scene.fit.elements_of[k],
                                         scene.materials.size()));
    scene.fit.smoothness = fit["smoothness"].get<double>();
    scene.fit.prior = fit["prior"].get<double>();
    scene.fit.max_parameters = fit["max_parameters"].get<int>();
    scene.fit.poisson_ratio = fit["poisson_ratio"].get<bool>();
    scene.threads = j["threads"].get<int>();
    return scene;
}

}  // namespace

json complete_scene_json(const json& document) { return scene_spec().validate(document, ""); }

Scene scene_from_json(const json& document, const std::filesystem::path& source)
{
    try {
        return convert(complete_scene_json(document), source);
    } catch (const SceneError& e) {
        if (source.empty()) throw;
        throw e.with_source(source.string());
    }
}

Scene load_scene(const std::filesystem::path& path)
{
    json document;
    try {
        document = read_json_file(path);
    } catch (const SceneError& e) {
        throw e.with_source(path.string());
    }
    return scene_from_json(document, path);
}

}  // namespace sinew::scene
