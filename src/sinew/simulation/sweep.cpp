#include <sinew/simulation/sweep.hpp>

#include <chrono>
#include <cmath>
#include <exception>

#include <fmt/format.h>

#include <sinew/common/atomic_file.hpp>
#include <sinew/common/error.hpp>
#include <sinew/common/log.hpp>
#include <sinew/scene/json_reader.hpp>
#include <sinew/scene/load_scene.hpp>
#include <sinew/simulation/simulation.hpp>

namespace sinew::simulation {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

std::string trimmed(const std::string& text)
{
    const std::size_t begin = text.find_first_not_of(" \t");
    if (begin == std::string::npos) return {};
    return text.substr(begin, text.find_last_not_of(" \t") - begin + 1);
}

/// Splits at the commas outside brackets, braces and double quotes.
std::vector<std::string> split_values(const std::string& text)
{
    std::vector<std::string> pieces;
    std::string piece;
    int depth = 0;
    bool quoted = false;
    for (std::size_t i = 0; i < text.size(); ++i) {
        const char c = text[i];
        if (quoted) {
            if (c == '\\' && i + 1 < text.size()) {
                piece += c;
                piece += text[++i];
                continue;
            }
            if (c == '"') quoted = false;
        } else if (c == '"') {
            quoted = true;
        } else if (c == '[' || c == '{') {
            ++depth;
        } else if (c == ']' || c == '}') {
            --depth;
        } else if (c == ',' && depth == 0) {
            pieces.push_back(piece);
            piece.clear();
            continue;
        }
        piece += c;
    }
    pieces.push_back(piece);
    return pieces;
}

std::string csv_field(const std::string& text)
{
    if (text.find_first_of(",\"\n") == std::string::npos) return text;
    std::string quoted = "\"";
    for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
    return quoted + "\"";
}

std::string exact_text(double value)
{
    return fmt::format("{:.17g}", value);
}

}  // namespace

SweepAxis parse_sweep_axis(const std::string& argument)
{
    const std::size_t equals = argument.find('=');
    if (equals == std::string::npos)
        fail("--set {}: expected POINTER=VALUE[,VALUE...], e.g. /materials/0/youngs_modulus=1e5,2e5", argument);
    SweepAxis axis;
    axis.pointer = trimmed(argument.substr(0, equals));
    if (axis.pointer.empty() || axis.pointer[0] != '/')
        fail("--set {}: '{}' is not a JSON pointer into the scene (it starts with '/', e.g. /time/dt)", argument,
             axis.pointer);
    try {
        (void)json::json_pointer(axis.pointer);
    } catch (const json::exception& e) {
        fail("--set {}: '{}' is not a valid JSON pointer ({})", argument, axis.pointer, e.what());
    }
    const std::vector<std::string> pieces = split_values(argument.substr(equals + 1));
    for (std::size_t k = 0; k < pieces.size(); ++k) {
        const std::string text = trimmed(pieces[k]);
        if (text.empty()) fail("--set {}: value {} of {} is empty", argument, k + 1, pieces.size());
        // JSON when it parses (numbers, booleans, quoted strings, arrays), else the bare word.
        json value = json::parse(text, nullptr, false);
        axis.values.push_back(value.is_discarded() ? json(text) : std::move(value));
    }
    return axis;
}

json sweep_document(const json& base, const std::vector<SweepAxis>& axes, const std::vector<int>& choice)
{
    json document = base;
    for (std::size_t k = 0; k < axes.size(); ++k) {
        const SweepAxis& axis = axes[k];
        const json::json_pointer pointer(axis.pointer);
        // Name the first part of the pointer that the scene lacks.
        json::json_pointer parent = pointer.parent_pointer();
        if (!document.contains(parent)) {
            json::json_pointer missing = parent;
            while (!missing.parent_pointer().empty() && !document.contains(missing.parent_pointer()))
                missing = missing.parent_pointer();
            throw SceneError(axis.pointer, fmt::format("--set: the scene has no {}", missing.to_string()));
        }
        json& container = document[parent];
        const std::string& key = pointer.back();
        if (container.is_array()) {
            const bool index = !key.empty() && key.find_first_not_of("0123456789") == std::string::npos;
            if (!index || std::stoull(key) >= container.size())
                throw SceneError(axis.pointer, fmt::format("--set: {} is an array of {} entries, '{}' is not an index "
                                                           "of one",
                                                           parent.to_string(), container.size(), key));
        } else if (!container.is_object()) {
            throw SceneError(axis.pointer, fmt::format("--set: {} is a {}, not an object or array",
                                                       parent.empty() ? std::string("the scene") : parent.to_string(),
                                                       container.type_name()));
        }
        document[pointer] = axis.values[static_cast<std::size_t>(choice[k])];
    }
    return document;
}

std::vector<std::vector<int>> sweep_combinations(const std::vector<SweepAxis>& axes)
{
    std::vector<std::vector<int>> combinations = {{}};
    for (const SweepAxis& axis : axes) {
        std::vector<std::vector<int>> longer;
        for (const std::vector<int>& prefix : combinations)
            for (int v = 0; v < static_cast<int>(axis.values.size()); ++v) {
                longer.push_back(prefix);
                longer.back().push_back(v);
            }
        combinations = std::move(longer);
    }
    return combinations;
}

std::string sweep_run_name(int index, int count)
{
    int digits = 3;
    for (int n = 1000; n < count; n *= 10) ++digits;
    return fmt::format("run_{:0{}d}", index, digits);
}

const char* to_string(SweepStatus status)
{
    switch (status) {
        case SweepStatus::OK: return "ok";
        case SweepStatus::DIVERGED: return "diverged";
        case SweepStatus::OUT_OF_TIME: return "out_of_time";
        case SweepStatus::FAILED: return "failed";
    }
    return "?";
}

std::string describe_choice(const std::vector<SweepAxis>& axes, const std::vector<int>& choice)
{
    std::string text;
    for (std::size_t k = 0; k < axes.size(); ++k)
        text += fmt::format("{}{}={}", k == 0 ? "" : ", ", axes[k].pointer,
                            axes[k].values[static_cast<std::size_t>(choice[k])].dump());
    return text;
}

std::vector<SweepRunResult> run_sweep(const fs::path& scene_path, const std::vector<SweepAxis>& axes,
                                      const SweepOptions& options, const Ensemble& ensemble)
{
    if (axes.empty()) fail("a sweep needs at least one --set POINTER=VALUES");
    for (std::size_t a = 0; a < axes.size(); ++a)
        for (std::size_t b = 0; b < a; ++b)
            if (axes[a].pointer == axes[b].pointer) fail("--set {} is given twice", axes[a].pointer);
    json base;
    try {
        base = scene::read_json_file(scene_path);
    } catch (const SceneError& e) {
        throw e.with_source(scene_path.string());
    }
    const std::vector<std::vector<int>> combinations = sweep_combinations(axes);
    const int count = static_cast<int>(combinations.size());
    // Every run's scene is checked before any runs, on every rank alike, so a bad value stops
    // the sweep at once, not after the runs before it.
    std::vector<scene::Scene> scenes;
    scenes.reserve(combinations.size());
    for (int k = 0; k < count; ++k) {
        const std::vector<int>& choice = combinations[static_cast<std::size_t>(k)];
        try {
            scenes.push_back(scene::scene_from_json(sweep_document(base, axes, choice), scene_path));
        } catch (const SceneError& e) {
            throw SceneError(e.json_path(),
                             fmt::format("{} ({}: {})", e.problem(), sweep_run_name(k, count), describe_choice(axes, choice)),
                             scene_path.string());
        }
        if (options.threads) scenes.back().threads = *options.threads;
    }
    if (!scenes.empty() && scenes.front().output.render)
        warn("a sweep renders no pictures (output.render): render a run's folder afterwards with `sinew render`");

    constexpr int FIELDS = 5;  // status, steps, iterations, wall seconds, final energy
    const std::vector<int> sizes(static_cast<std::size_t>(count), FIELDS);
    std::vector<std::string> messages(static_cast<std::size_t>(count));
    int finished_here = 0;
    const TaskResults shared = run_tasks(ensemble, sizes, [&](int k, std::span<double> buffer) {
        const auto start = std::chrono::steady_clock::now();
        SweepRunResult result;
        result.run = k;
        result.choice = combinations[static_cast<std::size_t>(k)];
        result.rank = ensemble.rank();
        const fs::path folder = options.output / sweep_run_name(k, count);
        try {
            Simulation simulation(scenes[static_cast<std::size_t>(k)]);
            fs::create_directories(folder);
            RunOptions run;
            run.output_directory = folder;
            run.max_steps = options.max_steps;
            const RunSummary summary = simulation.run(run);
            result.steps = summary.steps;
            result.newton_iterations = std::lround(summary.mean_iterations * summary.steps);
            const time_integration::State& state = simulation.state();
            result.final_energy =
                simulation.model().potential().value(state.q) + simulation.model().mass().kinetic_energy(state.v);
            result.status = summary.diverged ? SweepStatus::DIVERGED
                            : summary.out_of_time ? SweepStatus::OUT_OF_TIME
                                                  : SweepStatus::OK;
            result.message = summary.message;
        } catch (const SceneError& e) {
            result.status = SweepStatus::FAILED;
            result.message = e.with_source(scene_path.string()).what();
        } catch (const std::exception& e) {
            result.status = SweepStatus::FAILED;
            result.message = e.what();
        }
        result.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        buffer[0] = static_cast<double>(result.status);
        buffer[1] = result.steps;
        buffer[2] = static_cast<double>(result.newton_iterations);
        buffer[3] = result.wall_seconds;
        buffer[4] = result.final_energy;
        messages[static_cast<std::size_t>(k)] = result.message;
        ++finished_here;
        if (options.on_run) options.on_run(result, finished_here);
    });

    std::vector<SweepRunResult> runs(static_cast<std::size_t>(count));
    for (int k = 0; k < count; ++k) {
        const double* buffer = shared.buffers.data() + FIELDS * k;
        SweepRunResult& r = runs[static_cast<std::size_t>(k)];
        r.run = k;
        r.choice = combinations[static_cast<std::size_t>(k)];
        r.status = static_cast<SweepStatus>(static_cast<int>(buffer[0]));
        r.steps = static_cast<int>(buffer[1]);
        r.newton_iterations = static_cast<long>(buffer[2]);
        r.wall_seconds = buffer[3];
        r.final_energy = buffer[4];
        r.rank = shared.ranks[static_cast<std::size_t>(k)];  // known only now: the schedule is dynamic
        // Only the runs that stopped early have a message worth sending.
        r.message = r.status == SweepStatus::OK ? std::string()
                                                : ensemble.broadcast(messages[static_cast<std::size_t>(k)], r.rank);
    }
    return runs;
}

void write_sweep_csv(const fs::path& path, const std::vector<SweepAxis>& axes, const std::vector<SweepRunResult>& runs)
{
    std::string text = "run";
    for (const SweepAxis& axis : axes) text += "," + csv_field(axis.pointer);
    text += ",status,steps,newton_iterations,wall_seconds,final_energy,rank,message\n";
    const int count = static_cast<int>(runs.size());
    for (const SweepRunResult& r : runs) {
        text += sweep_run_name(r.run, count);
        for (std::size_t k = 0; k < axes.size(); ++k)
            text += "," + csv_field(axes[k].values[static_cast<std::size_t>(r.choice[k])].dump());
        // Energies round-trip (17 digits); times to the millisecond.
        text += fmt::format(",{},{},{},{:.3f},{},{},{}\n", to_string(r.status), r.steps, r.newton_iterations,
                            r.wall_seconds, exact_text(r.final_energy), r.rank, csv_field(r.message));
    }
    if (path.has_parent_path()) fs::create_directories(path.parent_path());
    write_file_atomically(path, text);
}

}  // namespace sinew::simulation
