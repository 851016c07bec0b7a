// sinew::scene for Python: scenes from a dict, a JSON string or a file, validated by the same
// spec as the CLI's; the reference page.

#include <sinew/common/error.hpp>
#include <sinew/scene/json_reader.hpp>
#include <sinew/scene/load_scene.hpp>
#include <sinew/scene/scene_spec.hpp>

#include <fmt/format.h>
#include <pybind11/stl/filesystem.h>

#include "bindings.hpp"
#include "handles.hpp"

namespace sinew::python {
namespace {

using nlohmann::json;

std::string type_name(const py::handle& o)
{
    return py::str(py::type::handle_of(o).attr("__name__"));
}

/// JSON of a Python value: dicts with str keys, lists and tuples, str, bool, int, float, None;
/// NumPy arrays and scalars through their tolist(); path-like objects as strings.
json to_json(const py::handle& o, const std::string& path)
{
    if (o.is_none()) return nullptr;
    if (py::isinstance<py::bool_>(o)) return o.cast<bool>();
    if (py::isinstance<py::int_>(o)) {
        try {
            return o.cast<long long>();
        } catch (const py::cast_error&) {
            return o.cast<double>();  // beyond 64 bits: as a number all the same
        }
    }
    if (py::isinstance<py::float_>(o)) return o.cast<double>();
    if (py::isinstance<py::str>(o)) return o.cast<std::string>();
    if (py::isinstance<py::dict>(o)) {
        json object = json::object();
        for (auto [key, value] : o.cast<py::dict>()) {
            if (!py::isinstance<py::str>(key))
                throw SceneError(path.empty() ? "/" : path,
                                 fmt::format("keys must be strings, got {} {}", type_name(key),
                                             std::string(py::repr(key))));
            const std::string name = key.cast<std::string>();
            object[name] = to_json(value, path + "/" + name);
        }
        return object;
    }
    if (py::isinstance<py::list>(o) || py::isinstance<py::tuple>(o)) {
        json array = json::array();
        std::size_t i = 0;
        for (const py::handle item : o)
            array.push_back(to_json(item, path + "/" + std::to_string(i++)));
        return array;
    }
    if (py::hasattr(o, "tolist")) return to_json(o.attr("tolist")(), path);
    if (py::hasattr(o, "__fspath__")) return py::str(o.attr("__fspath__")()).cast<std::string>();
    throw SceneError(
        path.empty() ? "/" : path,
        fmt::format("a {} cannot be written in JSON (use dicts, lists, strings, numbers, "
                    "booleans)",
                    type_name(o)));
}

py::object to_python(const json& j)
{
    switch (j.type()) {
        case json::value_t::null:
            return py::none();
        case json::value_t::boolean:
            return py::bool_(j.get<bool>());
        case json::value_t::number_integer:
            return py::int_(j.get<long long>());
        case json::value_t::number_unsigned:
            return py::int_(j.get<unsigned long long>());
        case json::value_t::number_float:
            return py::float_(j.get<double>());
        case json::value_t::string:
            return py::str(j.get<std::string>());
        case json::value_t::array: {
            py::list list;
            for (const json& item : j) list.append(to_python(item));
            return list;
        }
        case json::value_t::object: {
            py::dict dict;
            for (const auto& [key, value] : j.items()) dict[py::str(key)] = to_python(value);
            return dict;
        }
        default:
            return py::none();
    }
}

py::tuple tuple3(const Vec3& v)
{
    return py::make_tuple(v.x(), v.y(), v.z());
}

}  // namespace

SceneHandle make_scene(json document, const std::filesystem::path& source)
{
    scene::Scene scene = scene::scene_from_json(document, source);
    return {std::move(scene), std::move(document)};
}

json to_scene_json(const py::handle& value, const std::string& path)
{
    return to_json(value, path);
}

void bind_scene(py::module_& m)
{
    py::class_<SceneHandle>(
        m, "Scene",
        "A validated scene (C++ sinew::scene::Scene): what to simulate and how.\n\n"
        "Make one with load_scene(path), scene_from_dict(d) or scene_from_json(text);\n"
        "all three validate against the scene spec (docs/scene.md, scene_reference())\n"
        "exactly as the sinew CLI does. The attributes below are read-only; to change a\n"
        "scene, edit to_dict() and make a new one.\n\n"
        "Example:\n"
        "    scene = sinew.scene_from_dict({\n"
        "        'mesh': {'box': {'max': [1, 0.1, 0.1], 'cells': [10, 1, 1]}},\n"
        "        'materials': [{'model': 'neo_hookean', 'youngs_modulus': 1e6,\n"
        "                       'poisson_ratio': 0.4}],\n"
        "        'fixed': [{'select': {'side': 'x_min'}}]})\n"
        "    scene.dt, scene.integrator      # (0.01, 'backward_euler')")
        .def_property_readonly(
            "name", [](const SceneHandle& s) { return s.scene.name; }, "The scene's name.")
        .def_property_readonly(
            "source", [](const SceneHandle& s) { return s.scene.source.string(); },
            "The scene file, or '' when made from a dict or a string.")
        .def_property_readonly(
            "integrator", [](const SceneHandle& s) { return s.scene.time.integrator; },
            "Time integrator name, e.g. 'backward_euler' (available_integrators()).")
        .def_property_readonly(
            "dt", [](const SceneHandle& s) { return s.scene.time.dt; }, "Time step h (s).")
        .def_property_readonly(
            "duration", [](const SceneHandle& s) { return s.scene.time.duration; },
            "Simulated duration (s).")
        .def_property_readonly(
            "frame_dt", [](const SceneHandle& s) { return s.scene.time.frame_dt; },
            "Time between frames (s); 0 means one frame per step.")
        .def_property_readonly(
            "gravity", [](const SceneHandle& s) { return tuple3(s.scene.gravity); },
            "Acceleration of gravity (m/s^2), a 3-tuple.")
        .def_property_readonly(
            "threads", [](const SceneHandle& s) { return s.scene.threads; },
            "Threads for element loops (0: all cores).")
        .def_property_readonly(
            "output_directory",
            [](const SceneHandle& s) { return s.scene.output.directory.string(); },
            "Where the scene asks its outputs to go (relative to the working directory).")
        .def_property_readonly(
            "num_materials", [](const SceneHandle& s) { return s.scene.materials.size(); },
            "Number of material assignments.")
        .def(
            "to_dict",
            [](const SceneHandle& s, bool complete) {
                return to_python(complete ? scene::complete_scene_json(s.document) : s.document);
            },
            py::arg("complete") = true,
            "The scene as a dict.\n\n"
            "Args:\n"
            "    complete: True gives every default filled in (what `sinew validate --print` "
            "shows);\n"
            "        False gives the document as it was given.")
        .def("__repr__", [](const SceneHandle& s) {
            return fmt::format("<sinew.Scene '{}': {}, dt = {}, duration = {}>", s.scene.name,
                               s.scene.time.integrator, s.scene.time.dt, s.scene.time.duration);
        });

    m.def(
        "load_scene",
        [](const std::filesystem::path& path) {
            json document;
            try {
                document = scene::read_json_file(path);
            } catch (const SceneError& e) {
                throw e.with_source(path.string());
            }
            return make_scene(std::move(document), path);
        },
        py::arg("path"),
        "Reads, validates and converts a scene file (the CLI's `sinew run` does the same).\n"
        "Relative mesh paths resolve against the file's folder.\n\n"
        "Args:\n"
        "    path: the scene file (JSON).\n\n"
        "Raises:\n"
        "    InputError: unreadable file or a JSON syntax error (with line).\n"
        "    SceneError: bad content, naming the file and the JSON path.");
    m.def(
        "scene_from_dict",
        [](const py::dict& d, const std::filesystem::path& source) {
            return make_scene(to_json(d, ""), source);
        },
        py::arg("d"), py::arg("source") = "",
        "Validates and converts a scene given as a dict (the JSON document as Python objects;\n"
        "NumPy arrays and scalars are accepted where JSON wants lists and numbers).\n\n"
        "Args:\n"
        "    d: the scene.\n"
        "    source: a file name to name in messages; relative mesh paths resolve against its\n"
        "        folder ('' -> the working directory).\n\n"
        "Raises:\n"
        "    SceneError: bad content (unknown keys with a 'did you mean' hint, wrong types,\n"
        "        out-of-range values), naming the JSON path; also for values JSON cannot hold.");
    m.def(
        "scene_from_json",
        [](const std::string& text, const std::string& source) {
            json document = scene::parse_json(text, source);
            return make_scene(std::move(document), source);
        },
        py::arg("text"), py::arg("source") = "<string>",
        "Parses (strictly: duplicate keys are errors), validates and converts a scene given as\n"
        "JSON text.\n\n"
        "Args:\n"
        "    text: the JSON document.\n"
        "    source: its name in messages; relative mesh paths resolve against its folder.\n\n"
        "Raises:\n"
        "    InputError: a syntax error, '<source>:<line>: ...'.\n"
        "    SceneError: a duplicate key or bad content, naming the JSON path.");
    m.def(
        "complete_scene",
        [](const py::dict& d) { return to_python(scene::complete_scene_json(to_json(d, ""))); },
        py::arg("d"),
        "The validated scene dict with every default filled in.\n\n"
        "Raises:\n"
        "    SceneError: as scene_from_dict.");
    m.def("scene_reference", &scene::scene_reference_markdown,
          "The scene file reference (docs/scene.md) as Markdown, generated from the spec.");
}

}  // namespace sinew::python
