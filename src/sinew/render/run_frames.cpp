#include <sinew/render/run_frames.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include <fmt/format.h>

#include <sinew/common/error.hpp>
#include <sinew/mesh/boundary_faces.hpp>
#include <sinew/mesh/read_vtk.hpp>

namespace sinew::render {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

/// frame_00042.vtu → frame_00042.png, and its number 42 (−1 when the name has none).
std::pair<std::string, int> image_name(const std::filesystem::path& vtu)
{
    static const std::regex numbered(R"(.*_(\d+))");
    const std::string stem = vtu.stem().string();
    std::smatch match;
    const int number = std::regex_match(stem, match, numbered) ? std::stoi(match[1]) : -1;
    return {stem + ".png", number};
}

/// The box of the vertices used by `F`.
std::pair<Vec3, Vec3> surface_box(const Points& x, const Triangles& F)
{
    Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
    Vec3 hi = -lo;
    for (Eigen::Index f = 0; f < F.rows(); ++f)
        for (int k = 0; k < 3; ++k) {
            const Vec3 p = x.row(F(f, k));
            lo = lo.cwiseMin(p);
            hi = hi.cwiseMax(p);
        }
    if (F.rows() == 0) lo = hi = Vec3::Zero();
    return {lo, hi};
}

/// Fields whose values are ids (one colour each), not magnitudes.
bool is_categorical(const std::string& field) { return field == "region" || field == "rank"; }

std::string label_of(const std::string& field)
{
    if (field == "rank") return "MPI rank";
    if (field == "displacement") return "displacement (m)";
    if (field == "energy_density") return "energy density (Pa)";
    if (field == "J") return "J = det F";
    return field;
}

/// Removes frame_NNNNN.png files of an earlier render that this one does not write, so a
/// video made from the folder holds this run only.
void remove_stale_images(const std::filesystem::path& directory, const std::set<std::string>& keep)
{
    static const std::regex image(R"(frame_\d+\.png)");
    std::error_code error;
    for (const auto& entry : std::filesystem::directory_iterator(directory, error)) {
        const std::string name = entry.path().filename().string();
        if (std::regex_match(name, image) && !keep.count(name)) std::filesystem::remove(entry.path(), error);
    }
}

}  // namespace

std::vector<PvdFrame> read_pvd(const std::filesystem::path& pvd)
{
    std::ifstream in(pvd);
    if (!in) throw InputError(pvd, 0, "cannot open the file (is this a run folder written by `sinew run`?)");
    static const std::regex dataset(R"(<DataSet\b([^>]*)>)");
    static const std::regex attribute(R"re(\b(timestep|file)\s*=\s*"([^"]*)")re");
    std::vector<PvdFrame> frames;
    std::string line;
    long number = 0;
    while (std::getline(in, line)) {
        ++number;
        for (auto it = std::sregex_iterator(line.begin(), line.end(), dataset); it != std::sregex_iterator(); ++it) {
            const std::string attributes = (*it)[1];
            PvdFrame frame;
            bool have_file = false;
            for (auto a = std::sregex_iterator(attributes.begin(), attributes.end(), attribute); a != std::sregex_iterator(); ++a) {
                if ((*a)[1] == "file") {
                    frame.file = pvd.parent_path() / std::string((*a)[2]);
                    have_file = true;
                } else {
                    try {
                        frame.time = std::stod((*a)[2]);
                    } catch (const std::exception&) {
                        throw InputError(pvd, number, fmt::format("timestep=\"{}\" is not a number", std::string((*a)[2])));
                    }
                }
            }
            if (!have_file) throw InputError(pvd, number, "a <DataSet> without a file attribute");
            frames.push_back(frame);
        }
    }
    if (frames.empty()) throw InputError(pvd, 0, "no <DataSet> entries: the collection lists no frames");
    return frames;
}

BoundarySurface boundary_surface(const Tets& T)
{
    BoundarySurface surface;
    surface.F = mesh::boundary_faces(T);
    std::map<std::array<int, 3>, int> index;
    auto key = [](int a, int b, int c) {
        std::array<int, 3> k = {a, b, c};
        std::sort(k.begin(), k.end());
        return k;
    };
    for (Eigen::Index f = 0; f < surface.F.rows(); ++f)
        index.emplace(key(surface.F(f, 0), surface.F(f, 1), surface.F(f, 2)), static_cast<int>(f));
    surface.owner = VecXi::Constant(surface.F.rows(), -1);
    for (Eigen::Index t = 0; t < T.rows(); ++t)
        for (const auto& face : mesh::TET_FACES) {
            const auto it = index.find(key(T(t, face[0]), T(t, face[1]), T(t, face[2])));
            if (it != index.end()) surface.owner[it->second] = static_cast<int>(t);
        }
    return surface;
}

const std::vector<std::string>& available_fields()
{
    static const std::vector<std::string> fields = {"displacement", "energy_density", "J", "region", "rank"};
    return fields;
}

Surface frame_surface(const mesh::TetMesh& frame, const BoundarySurface& boundary, const std::string& field,
                      const std::filesystem::path& source)
{
    Surface surface;
    surface.x = frame.X;
    surface.F = boundary.F;
    if (field == "displacement") {
        const auto it = frame.point_data.find("displacement");
        if (it == frame.point_data.end() || it->second.cols() != 3)
            throw InputError(source, 0, "has no 3-component point field 'displacement' to colour by");
        surface.values = it->second.rowwise().norm();
        surface.location = FieldLocation::VERTEX;
        return surface;
    }
    surface.location = FieldLocation::FACE;
    surface.values.resize(boundary.F.rows());
    if (field == "region") {
        if (frame.region.size() != frame.T.rows()) throw InputError(source, 0, "has no region tags to colour by");
        for (Eigen::Index f = 0; f < boundary.F.rows(); ++f) surface.values[f] = frame.region[boundary.owner[f]];
        return surface;
    }
    const auto it = frame.cell_data.find(field);
    if (it == frame.cell_data.end() && field == "rank")
        throw InputError(source, 0, "has no cell field 'rank' to colour by: each element's rank is written by runs on "
                                    "several ranks with \"output\": {\"distributed_frames\": \"pieces\"}");
    if (it == frame.cell_data.end()) {
        std::string known;
        for (const std::string& name : available_fields()) known += (known.empty() ? "" : ", ") + name;
        throw InputError(source, 0, fmt::format("has no cell field '{}' to colour by (fields: {})", field, known));
    }
    for (Eigen::Index f = 0; f < boundary.F.rows(); ++f) surface.values[f] = it->second[boundary.owner[f]];
    return surface;
}

ColorScale color_scale_of(const std::string& field, const std::vector<VecX>& values,
                          const std::optional<std::pair<double, double>>& range)
{
    ColorScale scale;
    scale.label = label_of(field);
    double lo = std::numeric_limits<double>::infinity();
    double hi = -lo;
    std::set<int> ids;
    for (const VecX& v : values)
        for (Eigen::Index i = 0; i < v.size(); ++i) {
            if (!std::isfinite(v[i])) continue;
            lo = std::min(lo, v[i]);
            hi = std::max(hi, v[i]);
            if (is_categorical(field)) ids.insert(static_cast<int>(std::lround(v[i])));
        }
    if (!(lo <= hi)) lo = hi = 0;
    if (is_categorical(field)) {
        scale.map = ColorMap::CATEGORICAL;
        scale.categories.assign(ids.begin(), ids.end());
        return scale;
    }
    if (field == "J") {
        // Diverging about J = 1 (no volume change), symmetric so that white means 1.
        scale.map = ColorMap::DIVERGING;
        const double d = std::max({std::abs(hi - 1), std::abs(1 - lo), 1e-6});
        scale.min = 1 - d;
        scale.max = 1 + d;
    } else {
        scale.map = ColorMap::SEQUENTIAL;
        scale.min = std::min(lo, 0.0);
        scale.max = hi > scale.min ? hi : scale.min + 1e-12;
    }
    if (range) {
        scale.min = range->first;
        scale.max = range->second;
    }
    return scale;
}

View view_of(const Vec3& lo, const Vec3& hi, const RenderOptions& options)
{
    const double aspect = static_cast<double>(options.width) / options.height;
    View view = view_of_box(lo, hi, aspect, options.up, options.view_direction);
    if (options.fov_y_degrees != view.camera.fov_y_degrees || options.view_direction) {
        const Vec3 d = view.camera.eye - view.camera.target;
        view.camera = frame_box(lo, hi, 0.7 * aspect, d, view.up, options.fov_y_degrees);
    }
    if (options.target) view.camera.target = *options.target;
    if (options.eye) view.camera.eye = *options.eye;
    if (options.eye || options.target) {
        // Clip distances around the new distance to the scene.
        const double radius = 0.5 * (hi - lo).norm();
        const double distance = (0.5 * (lo + hi) - view.camera.eye).norm();
        view.camera.near = std::max(1e-4 * std::max(distance, radius), distance - 4 * radius);
        view.camera.far = distance + 8 * radius;
    }
    return view;
}

RenderSummary render_run(const std::filesystem::path& run_directory, const std::filesystem::path& frames_directory,
                         const RenderOptions& options, const std::function<void(int, int)>& on_frame)
{
    const auto start = Clock::now();
    if (std::find(available_fields().begin(), available_fields().end(), options.field) == available_fields().end())
        fail("render: unknown field '{}' (displacement, energy_density, J or region)", options.field);
    const std::vector<PvdFrame> frames = read_pvd(run_directory / "frames.pvd");

    // Read every frame first: the camera and the colour range span the whole run.
    std::optional<BoundarySurface> boundary;
    std::vector<Surface> surfaces;
    std::vector<VecX> values;
    Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
    Vec3 hi = -lo;
    for (const PvdFrame& frame : frames) {
        const mesh::TetMesh mesh = mesh::read_vtu_or_pvtu(frame.file);
        if (!boundary) boundary = boundary_surface(mesh.T);
        if (mesh.T.rows() == 0 || mesh.X.rows() <= boundary->F.maxCoeff())
            throw InputError(frame.file, 0, "its tets differ from those of the run's first frame");
        surfaces.push_back(frame_surface(mesh, *boundary, options.field, frame.file));
        const auto [a, b] = surface_box(surfaces.back().x, surfaces.back().F);
        lo = lo.cwiseMin(a);
        hi = hi.cwiseMax(b);
        values.push_back(surfaces.back().values);
    }
    const ColorScale scale = color_scale_of(options.field, values, options.range);
    ColorScale shown = scale;
    shown.show_bar = options.color_bar;
    const View view = view_of(lo, hi, options);

    Renderer renderer(options.width, options.height, options.samples);
    std::filesystem::create_directories(frames_directory);
    RenderSummary summary;
    summary.device = renderer.device();
    std::set<std::string> names;
    for (const PvdFrame& frame : frames) names.insert(image_name(frame.file).first);
    remove_stale_images(frames_directory, names);
    summary.first_frame = std::max(0, image_name(frames.front().file).second);
    for (std::size_t i = 0; i < surfaces.size(); ++i) {
        const auto frame_start = Clock::now();
        write_png(frames_directory / image_name(frames[i].file).first, renderer.render(surfaces[i], view, shown));
        summary.render_seconds += seconds_since(frame_start);
        ++summary.frames;
        if (on_frame) on_frame(static_cast<int>(i) + 1, static_cast<int>(surfaces.size()));
    }
    if (frames.size() > 1) {
        std::vector<double> dt;
        for (std::size_t i = 1; i < frames.size(); ++i) dt.push_back(frames[i].time - frames[i - 1].time);
        std::nth_element(dt.begin(), dt.begin() + static_cast<long>(dt.size() / 2), dt.end());
        const double median = dt[dt.size() / 2];
        if (median > 0) summary.fps = std::clamp(1 / median, 1.0, 120.0);
    }
    summary.seconds = seconds_since(start);
    return summary;
}

LiveRenderer::LiveRenderer(const RenderOptions& options, std::filesystem::path frames_directory)
    : m_options(options), m_directory(std::move(frames_directory)), m_renderer(options.width, options.height, options.samples)
{
    if (std::find(available_fields().begin(), available_fields().end(), options.field) == available_fields().end())
        fail("render: unknown field '{}' (displacement, energy_density, J or region)", options.field);
}

void LiveRenderer::render(const std::filesystem::path& vtu)
{
    const auto start = Clock::now();
    const mesh::TetMesh mesh = mesh::read_vtu_or_pvtu(vtu);
    if (!m_boundary) m_boundary = boundary_surface(mesh.T);
    const Surface surface = frame_surface(mesh, *m_boundary, m_options.field, vtu);
    if (!m_view) {
        // Seen from where the first frame's own box is seen best (a beam from its long side),
        // framing that box grown on every side by 35 % of its half-diagonal.
        const auto [lo, hi] = surface_box(surface.x, surface.F);
        const double margin = std::max(0.35 * 0.5 * (hi - lo).norm(), 1e-9);
        RenderOptions options = m_options;
        if (!options.view_direction) {
            const View first = view_of(lo, hi, m_options);
            options.view_direction = first.camera.eye - first.camera.target;
        }
        m_view = view_of(lo - Vec3::Constant(margin), hi + Vec3::Constant(margin), options);
    }
    // The range only grows, so colours never mean less than they did in an earlier frame.
    std::vector<VecX> values = {surface.values};
    if (m_frames > 0 && !is_categorical(m_options.field)) values.push_back((VecX(2) << m_min, m_max).finished());
    ColorScale scale = color_scale_of(m_options.field, values, m_options.range);
    if (scale.map == ColorMap::CATEGORICAL) {
        for (int id : scale.categories)
            if (std::find(m_categories.begin(), m_categories.end(), id) == m_categories.end()) m_categories.push_back(id);
        std::sort(m_categories.begin(), m_categories.end());
        scale.categories = m_categories;
    } else {
        m_min = scale.min;
        m_max = scale.max;
    }
    scale.show_bar = m_options.color_bar;
    std::filesystem::create_directories(m_directory);
    write_png(m_directory / image_name(vtu).first, m_renderer.render(surface, *m_view, scale));
    ++m_frames;
    m_seconds += std::chrono::duration<double>(Clock::now() - start).count();
}

}  // namespace sinew::render
