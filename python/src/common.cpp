// sinew::common for Python: the exception classes, log forwarding, threads and the version.

#include <sinew/common/error.hpp>
#include <sinew/common/log.hpp>
#include <sinew/common/parallel.hpp>

#include <atomic>
#include <mutex>
#include <utility>

#include "bindings.hpp"

namespace sinew::python {
namespace {

// The exception classes live as long as the interpreter: leaked on purpose, since a static
// py::object would be destroyed after Python is finalized.
PyObject* g_error = nullptr;
PyObject* g_input_error = nullptr;
PyObject* g_scene_error = nullptr;

PyObject* new_exception(py::module_& m, const char* name, const char* doc, py::tuple bases)
{
    const std::string qualified = std::string("sinew.") + name;
    PyObject* type = PyErr_NewExceptionWithDoc(qualified.c_str(), doc, bases.ptr(), nullptr);
    if (type == nullptr) throw py::error_already_set();
    m.add_object(name, py::handle(type));  // the module keeps a reference; so does g_*
    Py_INCREF(type);
    return type;
}

/// Raises `type(message)` with extra attributes set on the exception object.
void raise(PyObject* type, const char* message, const py::dict& attributes)
{
    py::object instance = py::reinterpret_borrow<py::object>(type)(message);
    for (auto [key, value] : attributes) py::setattr(instance, key, value);
    PyErr_SetObject(type, instance.ptr());
}

// Messages logged while the GIL is released (during steps, assembly) cannot call into Python
// (a thread waiting for the GIL while the main thread waits for it would deadlock), so the
// sink only queues them; flush_log() hands them to Python's logging module.
std::mutex g_queue_mutex;
std::vector<std::pair<LogLevel, std::string>> g_queue;
std::atomic<bool> g_queue_nonempty{false};

void queue_message(LogLevel level, const std::string& message)
{
    std::lock_guard lock(g_queue_mutex);
    g_queue.emplace_back(level, message);
    g_queue_nonempty = true;
}

LogLevel to_log_level(const std::string& name)
{
    if (name == "debug") return LogLevel::DEBUG;
    if (name == "info") return LogLevel::INFO;
    if (name == "warning") return LogLevel::WARNING;
    value_error("unknown log level '" + name + "'; available: debug, info, warning");
}

const char* log_level_name(LogLevel level)
{
    switch (level) {
        case LogLevel::DEBUG:
            return "debug";
        case LogLevel::INFO:
            return "info";
        case LogLevel::WARNING:
            return "warning";
    }
    return "info";
}

}  // namespace

void flush_log()
{
    if (!g_queue_nonempty) return;
    std::vector<std::pair<LogLevel, std::string>> messages;
    {
        std::lock_guard lock(g_queue_mutex);
        messages.swap(g_queue);
        g_queue_nonempty = false;
    }
    py::object logger = py::module_::import("logging").attr("getLogger")("sinew");
    for (const auto& [level, message] : messages) {
        const char* method = level == LogLevel::WARNING ? "warning"
                             : level == LogLevel::INFO  ? "info"
                                                        : "debug";
        logger.attr(method)(message);
    }
}

FlushLog::~FlushLog()
{
    // Runs with the GIL held, possibly while a C++ exception unwinds: never throw from here.
    try {
        flush_log();
    } catch (py::error_already_set& e) {
        e.discard_as_unraisable("sinew log forwarding");
    } catch (...) {
    }
}

void bind_common(py::module_& m)
{
    g_error = new_exception(
        m, "Error",
        "Base of every error the Sinew library raises on purpose (C++ sinew::Error).\n\n"
        "A subclass of RuntimeError. The message is the library's, unchanged: it says\n"
        "where (file and line, or JSON path) and what is wrong.",
        py::make_tuple(py::handle(PyExc_RuntimeError)));
    g_input_error =
        new_exception(m, "InputError",
                      "Bad input read from a file (C++ sinew::InputError): a mesh or scene file\n"
                      "that is missing, unreadable or malformed.\n\n"
                      "A subclass of sinew.Error and ValueError. The message is\n"
                      "'<file>:<line>: <problem>' (line left out when not meaningful).\n\n"
                      "Attributes:\n"
                      "    file (str): the file being read.\n"
                      "    line (int): 1-based line number, 0 when not meaningful.\n"
                      "    problem (str): what is wrong.",
                      py::make_tuple(py::handle(g_error), py::handle(PyExc_ValueError)));
    g_scene_error = new_exception(
        m, "SceneError",
        "A bad value in a scene (C++ sinew::SceneError): unknown key, wrong type,\n"
        "out-of-range value, a selector that selects nothing.\n\n"
        "A subclass of sinew.Error and ValueError. The message is\n"
        "'<source>: <json path>: <problem>' (source left out when unknown).\n\n"
        "Attributes:\n"
        "    json_path (str): JSON pointer of the value, e.g. '/materials/0/poisson_ratio'.\n"
        "    problem (str): what is wrong.",
        py::make_tuple(py::handle(g_error), py::handle(PyExc_ValueError)));

    py::register_exception_translator([](std::exception_ptr p) {
        try {
            if (p) std::rethrow_exception(p);
        } catch (const InputError& e) {
            py::dict attributes;
            attributes["file"] = e.file().string();
            attributes["line"] = e.line();
            attributes["problem"] = e.problem();
            raise(g_input_error, e.what(), attributes);
        } catch (const SceneError& e) {
            py::dict attributes;
            attributes["json_path"] = e.json_path();
            attributes["problem"] = e.problem();
            raise(g_scene_error, e.what(), attributes);
        } catch (const Error& e) {
            raise(g_error, e.what(), py::dict());
        }
    });

    set_log_sink(queue_message);

    m.def(
        "set_log_level", [](const std::string& level) { set_log_level(to_log_level(level)); },
        py::arg("level"),
        "Drops library messages below `level` before they reach Python.\n\n"
        "Args:\n"
        "    level: 'debug', 'info' (the default) or 'warning'.\n\n"
        "Messages that pass go to Python's logging module, logger 'sinew' (warnings show on\n"
        "stderr unless logging is configured otherwise).");
    m.def(
        "log_level", [] { return log_level_name(log_level()); },
        "The current library log level: 'debug', 'info' or 'warning'.");
    m.def(
        "max_threads", [] { return max_threads(); },
        "Number of threads Sinew's element loops use now (a simulation limits it to its\n"
        "scene's `threads` while it lives). Results do not depend on it.");
    m.attr("__version__") = SINEW_VERSION;
}

}  // namespace sinew::python
