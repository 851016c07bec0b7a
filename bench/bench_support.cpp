#include "bench_support.hpp"

#include <sinew/common/blas_threads.hpp>
#include <sinew/mesh/read_mesh.hpp>
#include <sinew/scene/load_scene.hpp>
#include <sinew/time_integration/backward_euler.hpp>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <thread>

#include "blas_info.hpp"

namespace sinew::bench {
namespace {

using nlohmann::json;

/// The real meshes of the issue: the bunny, the armadillo and the hand, with their tet counts.
struct RealMesh {
    std::string name;
    std::string file;
    int tets;
};
const std::vector<RealMesh> REAL_MESHES = {
    {"bunny", "polyfem_bunny.msh", 19379},
    {"armadillo", "polyfem_Armadillo13K.msh", 54985},
    {"hand", "libigl_hand.mesh", 29998},
};

json vec3_json(const Vec3& v)
{
    return json::array({v.x(), v.y(), v.z()});
}

/// Where a real mesh's bounding box is after the scene's normalization (longest side 1 m).
struct Frame {
    Vec3 lo;
    Vec3 hi;
    int axis;  // longest axis: the beam's length direction, clamped at its low end
};

Frame frame_of(const Points& X)
{
    Frame f{X.colwise().minCoeff().transpose(), X.colwise().maxCoeff().transpose(), 0};
    (f.hi - f.lo).maxCoeff(&f.axis);
    return f;
}

}  // namespace

Options& options()
{
    static Options instance;
    return instance;
}

const std::vector<MeshCase>& known_cases()
{
    // Boxes of cubic cells about 2:1:1, so all sizes share a shape: 960, 9 720, 100 800 and
    // 998 460 tets.
    static const std::vector<MeshCase> cases = [] {
        std::vector<MeshCase> list = {
            {"box_1k", Vec3i(10, 4, 4), {}, true, 0},
            {"box_10k", Vec3i(20, 9, 9), {}, true, 0},
            {"box_100k", Vec3i(42, 20, 20), {}, true, 0},
            {"box_1M", Vec3i(90, 43, 43), {}, false, 0},
        };
        for (MeshCase& c : list) c.tets = 6 * c.cells.prod();
        for (const auto& [name, file, tets] : REAL_MESHES)
            list.push_back({name, Vec3i::Zero(), file, true, tets});
        return list;
    }();
    return cases;
}

std::vector<MeshCase> box_cases()
{
    std::vector<MeshCase> list;
    for (const MeshCase& c : known_cases()) {
        if (!c.is_box()) continue;
        if (options().smoke && c.name != "box_1k") continue;
        if (c.name == "box_1M" && !options().large) continue;
        list.push_back(c);
    }
    return list;
}

std::vector<MeshCase> real_cases(std::string* why_not)
{
    std::vector<MeshCase> list;
    std::vector<std::string> missing;
    for (MeshCase c : known_cases()) {
        if (c.is_box()) continue;
        const std::filesystem::path path = options().meshes_dir / c.file;
        if (std::filesystem::exists(path)) {
            c.file = path;
            list.push_back(c);
        } else {
            missing.push_back(c.file.string());
        }
    }
    if (options().smoke) {
        if (why_not) *why_not = "smoke mode runs the smallest box only";
        return {};
    }
    if (why_not) {
        if (!std::filesystem::is_directory(options().meshes_dir))
            *why_not = fmt::format("{} is absent: skipping the bunny, the armadillo and the hand",
                                   options().meshes_dir.string());
        else if (!missing.empty())
            *why_not = fmt::format("missing in {}: {} (skipped)", options().meshes_dir.string(),
                                   fmt::join(missing, ", "));
        else
            why_not->clear();
    }
    return list;
}

std::vector<MeshCase> all_cases()
{
    std::vector<MeshCase> list = box_cases();
    for (MeshCase& c : real_cases()) list.push_back(std::move(c));
    return list;
}

std::optional<MeshCase> find_case(std::string_view name)
{
    for (MeshCase c : known_cases())
        if (c.name == name) {
            if (!c.is_box()) c.file = options().meshes_dir / c.file;
            return c;
        }
    return std::nullopt;
}

scene::Scene make_scene(const MeshCase& mesh_case)
{
    json mesh;
    json fixed;
    if (mesh_case.is_box()) {
        const Vec3i& n = mesh_case.cells;
        const Vec3 size = n.cast<double>() / n.x();  // cubic cells, 1 m long
        mesh = {{"box",
                 {{"min", vec3_json(Vec3::Zero())},
                  {"max", vec3_json(size)},
                  {"cells", json::array({n.x(), n.y(), n.z()})}}}};
        fixed = json::array({{{"select", {{"side", "x_min"}}}}});
    } else {
        // Real meshes come in their own units: scale the longest side to 1 m, the low corner to
        // the origin, so that gravity and the material mean the same on every mesh.
        const mesh::TetMesh raw = mesh::read_mesh(mesh_case.file);
        const Frame f = frame_of(raw.X);
        const double scale = 1.0 / (f.hi - f.lo).maxCoeff();
        mesh = {{"file", mesh_case.file.string()},
                {"scale", scale},
                {"translate", vec3_json(-scale * f.lo)}};
        // Clamp the 5 % slab at the low end of the longest axis (a side alone may hold only a
        // vertex or two of a curved surface).
        Vec3 normal = Vec3::Zero();
        normal[f.axis] = 1;
        fixed = json::array(
            {{{"select",
               {{"half_space",
                 {{"point", vec3_json(0.05 * normal)}, {"normal", vec3_json(normal)}}}}}}});
    }
    const json document = {
        {"name", mesh_case.name},
        {"mesh", mesh},
        {"materials", json::array({{{"model", std::string(BodyParameters::model)},
                                    {"youngs_modulus", BodyParameters::youngs_modulus},
                                    {"poisson_ratio", BodyParameters::poisson_ratio},
                                    {"density", BodyParameters::density}}})},
        {"fixed", fixed},
        {"loads", {{"gravity", json::array({0, -9.81, 0})}}},
        {"time", {{"integrator", "backward_euler"}, {"dt", BodyParameters::dt}, {"duration", 1.0}}},
        {"output", {{"vtu", false}, {"obj", false}, {"stats", false}}},
    };
    return scene::scene_from_json(document);
}

std::unique_ptr<time_integration::IncrementalPotential> Problem::objective() const
{
    // q_bent's fixed entries are at rest, so it is also the target of the fixed DOFs.
    return std::make_unique<time_integration::IncrementalPotential>(model->system(), q_bent, v_zero,
                                                                    h, 1.0, q_bent, mass_entries);
}

const Problem& problem(const MeshCase& mesh_case)
{
    static std::map<std::string, std::unique_ptr<Problem>> cache;
    auto& slot = cache[mesh_case.name];
    if (slot) return *slot;

    auto p = std::make_unique<Problem>();
    p->mesh_case = mesh_case;
    p->model = std::make_unique<simulation::Model>(make_scene(mesh_case));
    const simulation::Model& model = *p->model;
    const Points& X = model.mesh().X;
    const Frame f = frame_of(X);
    const int a = f.axis;
    const int b = (a + 1) % 3;
    const int c = (a + 2) % 3;
    const double length = f.hi[a] - f.lo[a];
    const Vec3 center = 0.5 * (f.lo + f.hi);
    // The bend and the twist grow from the clamped end (s = 0) to the free end (s = 1).
    const double clamp_end = f.lo[a] + (mesh_case.is_box() ? 0.0 : 0.05 * length);
    p->q_bent = model.rest_positions();
    for (int v = 0; v < model.mesh().num_vertices(); ++v) {
        const double s = std::max(0.0, (X(v, a) - clamp_end) / length);
        const double theta = 0.25 * s;
        const double yb = X(v, b) - center[b];
        const double yc = X(v, c) - center[c];
        p->q_bent[3 * v + b] =
            center[b] + std::cos(theta) * yb - std::sin(theta) * yc - 0.1 * length * s * s;
        p->q_bent[3 * v + c] = center[c] + std::sin(theta) * yb + std::cos(theta) * yc;
    }
    const fem::DofMap& dofs = model.dofs();
    for (int i = 0; i < dofs.num_full(); ++i)
        if (dofs.is_fixed(i)) p->q_bent[i] = model.rest_positions()[i];
    p->v_zero = VecX::Zero(p->q_bent.size());
    p->mass_entries = time_integration::mass_hessian_entries(model.system());
    slot = std::move(p);
    return *slot;
}

ThreadScope::ThreadScope(int threads)
    : m_limit(static_cast<std::size_t>(threads)), m_previous_blas_threads(blas_threads())
{
    set_blas_threads(threads);
}

ThreadScope::~ThreadScope()
{
    if (m_previous_blas_threads > 0) set_blas_threads(m_previous_blas_threads);
}

std::vector<int> thread_counts()
{
    if (options().max_threads <= 1) return {1};
    return {1, options().max_threads};
}

double median(std::vector<double> values)
{
    if (values.empty()) return 0;
    const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
    std::nth_element(values.begin(), middle, values.end());
    if (values.size() % 2 == 1) return *middle;
    return 0.5 * (*middle + *std::max_element(values.begin(), middle));
}

int& failed_benchmarks()
{
    static int count = 0;
    return count;
}

CpuSample cpu_sample()
{
    CpuSample sample;
    // "cpu  user nice system idle iowait irq softirq steal ...", all CPUs summed.
    if (std::FILE* f = std::fopen("/proc/stat", "r")) {
        long long v[8] = {};
        if (std::fscanf(f, "cpu %lld %lld %lld %lld %lld %lld %lld %lld", &v[0], &v[1], &v[2],
                        &v[3], &v[4], &v[5], &v[6], &v[7]) == 8) {
            sample.machine_busy = v[0] + v[1] + v[2] + v[5] + v[6] + v[7];
            sample.machine_total = sample.machine_busy + v[3] + v[4];
        }
        std::fclose(f);
    }
    // Fields 14 and 15 of /proc/self/stat (utime, stime), after the parenthesized name.
    if (std::FILE* f = std::fopen("/proc/self/stat", "r")) {
        char line[1024];
        if (std::fgets(line, sizeof line, f) != nullptr) {
            const char* rest = std::strrchr(line, ')');
            long long utime = 0, stime = 0;
            if (rest != nullptr &&
                std::sscanf(rest + 2, "%*c %*d %*d %*d %*d %*d %*u %*u %*u %*u %*u %lld %lld",
                            &utime, &stime) == 2)
                sample.own = utime + stime;
        }
        std::fclose(f);
    }
    return sample;
}

double other_cores(const CpuSample& from, const CpuSample& to)
{
    const double cpus = std::max(1, options().max_threads);
    const double elapsed_per_cpu =
        static_cast<double>(to.machine_total - from.machine_total) / cpus;
    if (elapsed_per_cpu <= 0) return 0;
    const double others =
        static_cast<double>((to.machine_busy - from.machine_busy) - (to.own - from.own));
    return std::clamp(others / elapsed_per_cpu, 0.0, cpus);
}

double wait_for_quiet_machine()
{
    using Clock = std::chrono::steady_clock;
    static Clock::time_point last_quiet{};
    static double last_cores = 0;
    static double waited = 0;
    const Options& o = options();
    if (o.wait_quiet <= 0 || waited >= o.wait_budget) return last_cores;
    if (Clock::now() - last_quiet < std::chrono::seconds(10)) return last_cores;
    const auto start = Clock::now();
    for (;;) {
        const CpuSample a = cpu_sample();
        std::this_thread::sleep_for(std::chrono::milliseconds(300));
        last_cores = other_cores(a, cpu_sample());
        const double so_far = std::chrono::duration<double>(Clock::now() - start).count();
        if (last_cores < 0.25 || so_far >= o.wait_quiet || waited + so_far >= o.wait_budget) {
            waited += so_far;
            if (last_cores < 0.25) last_quiet = Clock::now();
            return last_cores;
        }
    }
}

double load_average()
{
    double load[1];
    return getloadavg(load, 1) == 1 ? load[0] : -1.0;
}

std::string with_threads(const std::string& name, int threads)
{
    return fmt::format("{}/threads={}", name, threads);
}

}  // namespace sinew::bench
