#include <sinew/fitting/measurements.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include <Eigen/LU>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <sinew/common/atomic_file.hpp>
#include <sinew/common/error.hpp>

namespace sinew::fitting {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string read_text(const fs::path& path)
{
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path, 0, "cannot open the file");
    std::ostringstream buffer;
    buffer << in.rdbuf();
    return buffer.str();
}

/// Line (1-based) of byte offset `offset` in `text`.
long line_of(const std::string& text, std::size_t offset)
{
    offset = std::min(offset, text.size());
    return 1 + static_cast<long>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(offset), '\n'));
}

[[noreturn]] void bad(const fs::path& file, const std::string& json_path, const std::string& problem)
{
    throw InputError(file, 0, fmt::format("{}: {}", json_path, problem));
}

double number(const fs::path& file, const json& value, const std::string& json_path)
{
    if (!value.is_number()) bad(file, json_path, "expected a number");
    const double d = value.get<double>();
    if (!std::isfinite(d)) bad(file, json_path, "expected a finite number");
    return d;
}

Vec3 vec3(const fs::path& file, const json& value, const std::string& json_path)
{
    if (!value.is_array() || value.size() != 3) bad(file, json_path, "expected an array of 3 numbers");
    Vec3 v;
    for (int i = 0; i < 3; ++i) v[i] = number(file, value[static_cast<std::size_t>(i)], fmt::format("{}/{}", json_path, i));
    return v;
}

void check_keys(const fs::path& file, const json& object, const std::string& json_path,
                const std::set<std::string>& known)
{
    if (!object.is_object()) bad(file, json_path.empty() ? "/" : json_path, "expected an object");
    for (const auto& [key, value] : object.items())
        if (!known.count(key)) {
            std::string list;
            for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
            bad(file, json_path + "/" + key, fmt::format("unknown key (the keys are {})", list));
        }
}

std::vector<std::string> split_csv(const std::string& line)
{
    std::vector<std::string> cells;
    std::string cell;
    std::stringstream in(line);
    while (std::getline(in, cell, ',')) {
        const auto first = cell.find_first_not_of(" \t\r");
        const auto last = cell.find_last_not_of(" \t\r");
        cells.push_back(first == std::string::npos ? std::string() : cell.substr(first, last - first + 1));
    }
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    return cells;
}

std::optional<double> parse_double(const std::string& cell)
{
    if (cell.empty()) return std::nullopt;
    double value = 0;
    const char* end = cell.data() + cell.size();
    const auto [ptr, ec] = std::from_chars(cell.data(), end, value);
    if (ec != std::errc() || ptr != end || !std::isfinite(value)) return std::nullopt;
    return value;
}

std::vector<Marker> read_markers(const fs::path& path)
{
    std::ifstream in(path);
    if (!in) throw InputError(path, 0, "cannot open the marker file");
    std::string line;
    if (!std::getline(in, line)) throw InputError(path, 1, "empty file: expected a header row");
    const std::vector<std::string> header = split_csv(line);
    std::map<std::string, int> column;
    for (int i = 0; i < static_cast<int>(header.size()); ++i) {
        if (column.count(header[i])) throw InputError(path, 1, fmt::format("column '{}' appears twice", header[i]));
        column[header[i]] = i;
    }
    static const std::set<std::string> KNOWN = {"id", "tet", "b0", "b1", "b2", "b3", "rest_x", "rest_y",
                                                "rest_z", "x", "y", "z", "sigma"};
    for (const std::string& name : header)
        if (!KNOWN.count(name))
            throw InputError(path, 1, fmt::format("unknown column '{}' (the columns are id, tet, b0, b1, b2, b3, "
                                                  "rest_x, rest_y, rest_z, x, y, z, sigma)", name));
    for (const char* name : {"id", "x", "y", "z", "sigma"})
        if (!column.count(name)) throw InputError(path, 1, fmt::format("missing column '{}'", name));
    const bool has_bary = column.count("tet") && column.count("b0") && column.count("b1") && column.count("b2") &&
                          column.count("b3");
    const bool has_rest = column.count("rest_x") && column.count("rest_y") && column.count("rest_z");
    if (!has_bary && !has_rest)
        throw InputError(path, 1, "markers need a rest-mesh location: columns tet, b0, b1, b2, b3 or rest_x, "
                                  "rest_y, rest_z");

    std::vector<Marker> markers;
    std::set<std::string> ids;
    long number_of_line = 1;
    while (std::getline(in, line)) {
        ++number_of_line;
        if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
        const std::vector<std::string> cells = split_csv(line);
        if (cells.size() != header.size())
            throw InputError(path, number_of_line,
                             fmt::format("{} cells, the header has {}", cells.size(), header.size()));
        auto cell = [&](const char* name) -> const std::string& { return cells[static_cast<std::size_t>(column.at(name))]; };
        auto value = [&](const char* name) {
            const std::optional<double> v = parse_double(cell(name));
            if (!v) throw InputError(path, number_of_line, fmt::format("column '{}': '{}' is not a number", name, cell(name)));
            return *v;
        };
        Marker m;
        m.line = number_of_line;
        m.id = cell("id");
        if (m.id.empty()) throw InputError(path, number_of_line, "empty marker id");
        if (!ids.insert(m.id).second) throw InputError(path, number_of_line, fmt::format("marker id '{}' appears twice", m.id));
        const bool row_bary = has_bary && !cell("tet").empty();
        if (row_bary) {
            const double tet = value("tet");
            if (tet != std::floor(tet) || tet < 0 || tet > std::numeric_limits<int>::max())
                throw InputError(path, number_of_line, fmt::format("column 'tet': '{}' is not a tet index", cell("tet")));
            m.tet = static_cast<int>(tet);
            m.barycentric = {value("b0"), value("b1"), value("b2"), value("b3")};
        } else if (has_rest) {
            m.rest = Vec3(value("rest_x"), value("rest_y"), value("rest_z"));
        } else {
            throw InputError(path, number_of_line, "column 'tet' is empty and there are no rest_x, rest_y, rest_z");
        }
        m.measured = Vec3(value("x"), value("y"), value("z"));
        m.sigma = value("sigma");
        if (!(m.sigma > 0)) throw InputError(path, number_of_line, fmt::format("sigma must be > 0, got {}", m.sigma));
        markers.push_back(std::move(m));
    }
    return markers;
}

}  // namespace

MeasurementSet read_measurements(const fs::path& path)
{
    const std::string text = read_text(path);
    json document;
    try {
        document = json::parse(text);
    } catch (const json::parse_error& e) {
        throw InputError(path, line_of(text, e.byte), fmt::format("not valid JSON ({})", e.what()));
    }
    check_keys(path, document, "", {"format", "version", "scene", "noise", "measurements"});
    if (!document.contains("measurements")) bad(path, "/measurements", "missing: expected an array of measurements");
    const json& list = document["measurements"];
    if (!list.is_array() || list.empty()) bad(path, "/measurements", "expected a non-empty array");
    MeasurementSet set;
    set.source = path;
    std::set<std::string> names;
    for (std::size_t i = 0; i < list.size(); ++i) {
        const std::string at = fmt::format("/measurements/{}", i);
        const json& item = list[i];
        check_keys(path, item, at, {"name", "contact", "radius", "direction", "displacement", "force",
                                    "force_sigma", "markers"});
        Measurement m;
        m.json_path = at;
        m.name = fmt::format("m{}", i);
        if (item.contains("name")) {
            if (!item["name"].is_string()) bad(path, at + "/name", "expected a string");
            m.name = item["name"].get<std::string>();
        }
        if (!names.insert(m.name).second) bad(path, at + "/name", fmt::format("name '{}' appears twice", m.name));
        for (const char* key : {"contact", "radius", "direction", "markers"})
            if (!item.contains(key)) bad(path, at + "/" + key, "missing");
        m.contact = vec3(path, item["contact"], at + "/contact");
        m.radius = number(path, item["radius"], at + "/radius");
        if (!(m.radius > 0)) bad(path, at + "/radius", "must be > 0");
        m.direction = vec3(path, item["direction"], at + "/direction");
        if (!(m.direction.norm() > 0)) bad(path, at + "/direction", "must not be zero");
        m.direction.normalize();
        if (item.contains("displacement")) m.displacement = number(path, item["displacement"], at + "/displacement");
        if (item.contains("force")) {
            m.force = number(path, item["force"], at + "/force");
            if (!item.contains("force_sigma")) bad(path, at + "/force_sigma", "missing: a measured force needs its σ (N)");
            m.force_sigma = number(path, item["force_sigma"], at + "/force_sigma");
            if (!(m.force_sigma > 0)) bad(path, at + "/force_sigma", "must be > 0");
        } else if (item.contains("force_sigma")) {
            bad(path, at + "/force_sigma", "given without a force");
        }
        if (!m.displacement && !m.force) bad(path, at, "needs a displacement, a force, or both");
        if (!item["markers"].is_string()) bad(path, at + "/markers", "expected the name of a CSV file");
        m.markers_file = path.parent_path() / item["markers"].get<std::string>();
        m.markers = read_markers(m.markers_file);
        if (m.markers.empty() && !m.force) throw InputError(m.markers_file, 0, "no markers and no force: nothing to fit");
        set.measurements.push_back(std::move(m));
    }
    return set;
}

void write_measurements(const fs::path& directory, const MeasurementSet& set)
{
    fs::create_directories(directory);
    json list = json::array();
    for (std::size_t i = 0; i < set.measurements.size(); ++i) {
        const Measurement& m = set.measurements[i];
        const std::string csv_name = fmt::format("markers_{:03d}.csv", i);
        std::string csv = "id,tet,b0,b1,b2,b3,x,y,z,sigma\n";
        for (const Marker& k : m.markers)
            csv += fmt::format("{},{},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g}\n", k.id, k.tet,
                               k.barycentric[0], k.barycentric[1], k.barycentric[2], k.barycentric[3], k.measured.x(),
                               k.measured.y(), k.measured.z(), k.sigma);
        write_file_atomically(directory / csv_name, csv);
        json item = {{"name", m.name},
                     {"contact", {m.contact.x(), m.contact.y(), m.contact.z()}},
                     {"radius", m.radius},
                     {"direction", {m.direction.x(), m.direction.y(), m.direction.z()}},
                     {"markers", csv_name}};
        if (m.displacement) item["displacement"] = *m.displacement;
        if (m.force) {
            item["force"] = *m.force;
            item["force_sigma"] = m.force_sigma;
        }
        list.push_back(item);
    }
    json document = {{"format", "sinew-measurements"}, {"version", 1}, {"measurements", list}};
    write_file_atomically(directory / "measurements.json", document.dump(2) + "\n");
}

std::pair<int, std::array<double, 4>> locate(const Points& X, const Tets& T, const Vec3& p)
{
    int best = -1;
    double best_min = -std::numeric_limits<double>::infinity();
    std::array<double, 4> best_b{};
    for (int e = 0; e < T.rows(); ++e) {
        const Vec3 x0 = X.row(T(e, 0)).transpose();
        Mat3 D;
        for (int a = 0; a < 3; ++a) D.col(a) = X.row(T(e, a + 1)).transpose() - x0;
        const Vec3 l = D.inverse() * (p - x0);
        const std::array<double, 4> b{1 - l.sum(), l[0], l[1], l[2]};
        const double smallest = *std::min_element(b.begin(), b.end());
        if (smallest > best_min) {
            best_min = smallest;
            best = e;
            best_b = b;
        }
    }
    return {best, best_b};
}

void attach_markers(const Points& X, const Tets& T, MeasurementSet& set)
{
    const double diagonal = (X.colwise().maxCoeff() - X.colwise().minCoeff()).norm();
    for (Measurement& m : set.measurements)
        for (Marker& k : m.markers) {
            if (k.rest) {
                auto [tet, b] = locate(X, T, *k.rest);
                // A point just off a curved surface: the nearest point of its best tet.
                double total = 0;
                for (double& c : b) total += (c = std::max(c, 0.0));
                for (double& c : b) c /= total;
                Vec3 p = Vec3::Zero();
                for (int a = 0; a < 4; ++a) p += b[a] * X.row(T(tet, a)).transpose();
                if ((p - *k.rest).norm() > 1e-2 * diagonal)
                    throw InputError(m.markers_file, k.line,
                                     fmt::format("marker '{}': rest position ({}, {}, {}) is not on the mesh", k.id,
                                                 k.rest->x(), k.rest->y(), k.rest->z()));
                k.tet = tet;
                k.barycentric = b;
                continue;
            }
            if (k.tet < 0 || k.tet >= T.rows())
                throw InputError(m.markers_file, k.line,
                                 fmt::format("marker '{}': tet {} does not exist (the mesh has {} tets)", k.id, k.tet, T.rows()));
            const double sum = k.barycentric[0] + k.barycentric[1] + k.barycentric[2] + k.barycentric[3];
            if (std::abs(sum - 1) > 1e-6)
                throw InputError(m.markers_file, k.line,
                                 fmt::format("marker '{}': barycentric coordinates sum to {}, not 1", k.id, sum));
            for (double b : k.barycentric)
                if (b < -0.01 || b > 1.01)
                    throw InputError(m.markers_file, k.line,
                                     fmt::format("marker '{}': barycentric coordinate {} outside [0, 1]", k.id, b));
        }
}

}  // namespace sinew::fitting
