#include <sinew/simulation/material_parameters.hpp>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <sinew/common/error.hpp>
#include <sinew/materials/lame.hpp>
#include <sinew/mesh/read_mesh.hpp>
#include <sinew/scene/spatial_expression.hpp>

namespace sinew::simulation {
namespace {

std::string trim(const std::string& text)
{
    const auto begin = text.find_first_not_of(" \t\r");
    if (begin == std::string::npos) return {};
    const auto end = text.find_last_not_of(" \t\r");
    return text.substr(begin, end - begin + 1);
}

std::vector<std::string> split_csv_line(const std::string& line)
{
    std::vector<std::string> cells;
    std::size_t start = 0;
    while (true) {
        const std::size_t comma = line.find(',', start);
        cells.push_back(trim(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start)));
        if (comma == std::string::npos) break;
        start = comma + 1;
    }
    return cells;
}

ParameterFile read_csv(const std::filesystem::path& path, int num_tets)
{
    std::ifstream in(path);
    if (!in) throw InputError(path, 0, "cannot open the parameter file");
    ParameterFile file{path, {}};
    std::vector<std::string> names;
    std::vector<std::vector<double>> values;
    std::string line;
    long line_number = 0;
    while (std::getline(in, line)) {
        ++line_number;
        const std::string content = trim(line);
        if (content.empty() || content[0] == '#') continue;
        const std::vector<std::string> cells = split_csv_line(content);
        if (names.empty()) {
            for (const std::string& name : cells) {
                if (name.empty()) throw InputError(path, line_number, "the header has an empty column name");
                if (std::find(names.begin(), names.end(), name) != names.end())
                    throw InputError(path, line_number, fmt::format("column '{}' appears twice in the header", name));
                names.push_back(name);
            }
            values.resize(names.size());
            continue;
        }
        if (cells.size() != names.size())
            throw InputError(path, line_number, fmt::format("{} entries, the header names {} columns ({})",
                                                            cells.size(), names.size(), fmt::join(names, ", ")));
        const long row = static_cast<long>(values.front().size());
        if (row >= num_tets)
            throw InputError(path, line_number, fmt::format("more rows than the mesh has tets ({})", num_tets));
        for (std::size_t c = 0; c < cells.size(); ++c) {
            const char* begin = cells[c].c_str();
            char* end = nullptr;
            errno = 0;
            const double value = std::strtod(begin, &end);
            if (cells[c].empty() || end != begin + cells[c].size() || errno == ERANGE || !std::isfinite(value))
                throw InputError(path, line_number, fmt::format("column '{}' (tet {}): '{}' is not a finite number",
                                                                names[c], row, cells[c]));
            values[c].push_back(value);
        }
    }
    if (names.empty()) throw InputError(path, line_number, "no header row (names of the quantities it holds)");
    if (static_cast<long>(values.front().size()) != num_tets)
        throw InputError(path, line_number, fmt::format("{} data rows, but the mesh has {} tets (one row per tet, "
                                                        "in the mesh's order)",
                                                        values.front().size(), num_tets));
    for (std::size_t c = 0; c < names.size(); ++c)
        file.columns[names[c]] = Eigen::Map<const VecX>(values[c].data(), static_cast<Eigen::Index>(values[c].size()));
    return file;
}

/// Where one quantity of a material entry comes from, ready to evaluate per tet.
struct Source {
    std::string origin;  // the JSON path or "file: column 'name'", for messages
    const scene::ScalarField* field = nullptr;
    const VecX* values = nullptr;  // a cell array or a file column (#T)
    std::shared_ptr<scene::SpatialExpression> expression;
};

Vec3 centroid(const mesh::TetMesh& mesh, int e)
{
    Vec3 c = Vec3::Zero();
    for (int a = 0; a < 4; ++a) c += mesh.X.row(mesh.T(e, a)).transpose() / 4;
    return c;
}

std::string where(const mesh::TetMesh& mesh, int e)
{
    const Vec3 c = centroid(mesh, e);
    return fmt::format("tet {} (centroid ({:.6g}, {:.6g}, {:.6g}))", e, c.x(), c.y(), c.z());
}

Source from_field(const scene::ScalarField& field, const mesh::TetMesh& mesh)
{
    Source source{field.json_path, &field, nullptr, nullptr};
    if (field.kind == scene::ScalarField::Kind::EXPRESSION) {
        try {
            source.expression = std::make_shared<scene::SpatialExpression>(field.text);
        } catch (const Error& e) {
            throw SceneError(field.json_path, e.what());
        }
    } else if (field.kind == scene::ScalarField::Kind::CELL_DATA) {
        const auto it = mesh.cell_data.find(field.text);
        if (it == mesh.cell_data.end()) {
            std::vector<std::string> names;
            for (const auto& [name, array] : mesh.cell_data) names.push_back(name);
            throw SceneError(field.json_path + "/cell_data",
                             fmt::format("the mesh has no cell array '{}' ({})", field.text,
                                         names.empty() ? std::string("it has none")
                                                       : fmt::format("it has: {}", fmt::join(names, ", "))));
        }
        source.values = &it->second;
    } else if (field.kind == scene::ScalarField::Kind::VALUES) {
        if (!field.values || field.values->size() != mesh.num_tets())
            throw SceneError(field.json_path, fmt::format("{} per-tet values for a mesh of {} tets",
                                                          field.values ? field.values->size() : 0, mesh.num_tets()));
        source.values = field.values.get();
    }
    return source;
}

double evaluate(const Source& source, const mesh::TetMesh& mesh, int e)
{
    double value = 0;
    if (source.values != nullptr) {
        value = (*source.values)[e];
    } else if (source.expression) {
        try {
            value = (*source.expression)(centroid(mesh, e));
        } catch (const Error& error) {
            throw SceneError(source.origin, fmt::format("{}: {}", where(mesh, e), error.what()));
        }
    } else {
        value = source.field->value;
    }
    if (!std::isfinite(value))
        throw SceneError(source.origin, fmt::format("{} at {} is not finite", value, where(mesh, e)));
    return value;
}

}  // namespace

ParameterFile read_parameter_file(const std::filesystem::path& path, int num_tets)
{
    std::string extension = path.extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(), [](unsigned char c) { return std::tolower(c); });
    if (extension != ".vtu" && extension != ".vtk") return read_csv(path, num_tets);
    if (!std::filesystem::exists(path)) throw InputError(path, 0, "cannot open the parameter file");
    const mesh::TetMesh cells = mesh::read_mesh(path);
    if (cells.num_tets() != num_tets)
        throw InputError(path, 0, fmt::format("{} cells, but the mesh has {} tets (one value per tet, in the mesh's "
                                              "order)",
                                              cells.num_tets(), num_tets));
    return {path, cells.cell_data};
}

BlockParameters block_parameters(const scene::MaterialAssignment& assignment, const materials::Material& material,
                                 const mesh::TetMesh& mesh, const std::vector<int>& elements,
                                 const ParameterFile* file, const std::vector<bool>* keep)
{
    const std::string& path = assignment.json_path;
    const auto names = material.parameter_names();
    const std::vector<std::string> lame_names{"youngs_modulus", "poisson_ratio", "mu", "lambda"};

    // Every quantity's source: the scene's, then the file's columns in their place.
    std::map<std::string, Source> sources;
    const auto add = [&](const std::string& name, const std::optional<scene::ScalarField>& field) {
        if (field) sources[name] = from_field(*field, mesh);
    };
    add("youngs_modulus", assignment.youngs_modulus);
    add("poisson_ratio", assignment.poisson_ratio);
    add("mu", assignment.mu);
    add("lambda", assignment.lambda);
    sources["density"] = from_field(assignment.density, mesh);
    std::map<std::string, Source> parameter_sources;
    for (const auto& [name, field] : assignment.parameters) parameter_sources[name] = from_field(field, mesh);
    if (file != nullptr) {
        const bool csv = file->path.extension() == ".csv" ||
                         (file->path.extension() != ".vtu" && file->path.extension() != ".vtk");
        for (const auto& [name, column] : file->columns) {
            Source source{fmt::format("{}: column '{}'", file->path.string(), name), nullptr, &column, nullptr};
            const bool is_parameter = std::find(names.begin(), names.end(), name) != names.end();
            const bool is_lame = std::find(lame_names.begin(), lame_names.end(), name) != lame_names.end();
            // The Lamé names that are also model parameters (mu, lambda) are parameters when the
            // scene gives no Lamé pair, and the pair's halves when it does.
            const bool lame_pair_in_scene = assignment.youngs_modulus || assignment.mu;
            if (is_parameter && !(is_lame && lame_pair_in_scene)) {
                parameter_sources[name] = source;
            } else if (is_lame || name == "density") {
                sources[name] = source;
            } else if (csv) {
                throw InputError(file->path, 1,
                                 fmt::format("column '{}' is no quantity of {} (youngs_modulus, poisson_ratio, mu, "
                                             "lambda, density, {})",
                                             name, material.name(), fmt::join(names, ", ")));
            }
        }
    }

    const bool young = sources.count("youngs_modulus") || sources.count("poisson_ratio");
    const bool lame = sources.count("mu") || sources.count("lambda");
    if (young && lame) throw SceneError(path, "give one Lamé pair (youngs_modulus with poisson_ratio, or mu with lambda), not both");
    for (const auto& [first, second] : {std::pair{"youngs_modulus", "poisson_ratio"}, std::pair{"mu", "lambda"}})
        if (sources.count(first) != sources.count(second))
            throw SceneError(path, fmt::format("'{}' needs '{}' beside it", sources.count(first) ? first : second,
                                               sources.count(first) ? second : first));
    if (!young && !lame) {
        std::vector<std::string> missing;
        for (std::size_t i = 0; i < names.size(); ++i)
            if (!parameter_sources.count(std::string(names[i])) && !material.parameter_default(i))
                missing.emplace_back(names[i]);
        if (!missing.empty())
            throw SceneError(path, fmt::format("needs a Lamé pair (youngs_modulus with poisson_ratio, or mu with lambda) "
                                               "or every parameter of {} in `parameters`; missing: {}",
                                               material.name(), fmt::join(missing, ", ")));
    }
    std::vector<std::pair<int, const Source*>> overrides;
    for (std::size_t i = 0; i < names.size(); ++i) {
        const auto it = parameter_sources.find(std::string(names[i]));
        if (it != parameter_sources.end()) overrides.emplace_back(static_cast<int>(i), &it->second);
    }

    BlockParameters out;
    const auto n = static_cast<Eigen::Index>(elements.size());
    Eigen::Index num_kept = n;
    if (keep != nullptr) num_kept = std::count_if(elements.begin(), elements.end(), [&](int e) {
        return (*keep)[static_cast<std::size_t>(e)];
    });
    out.rows.resize(num_kept, static_cast<Eigen::Index>(names.size()));
    out.density.resize(n);
    // Without a Lamé pair the row starts from the model's defaults (for the parameters that have one).
    std::vector<double> defaults(names.size(), 0.0);
    for (std::size_t i = 0; i < names.size(); ++i) defaults[i] = material.parameter_default(i).value_or(0.0);
    std::vector<double> row = defaults;
    Eigen::Index kept = 0;
    for (Eigen::Index i = 0; i < n; ++i) {
        const int e = elements[static_cast<std::size_t>(i)];
        if (young || lame) {
            materials::Lame moduli{0, 0};
            try {
                moduli = young ? materials::lame_from_young_poisson(evaluate(sources.at("youngs_modulus"), mesh, e),
                                                                    evaluate(sources.at("poisson_ratio"), mesh, e))
                               : materials::Lame{evaluate(sources.at("mu"), mesh, e),
                                                 evaluate(sources.at("lambda"), mesh, e)};
            } catch (const SceneError&) {
                throw;
            } catch (const Error& error) {
                throw SceneError(path, fmt::format("{}: {}", where(mesh, e), error.what()));
            }
            row = material.parameters_from_lame(moduli.mu, moduli.lambda);
        }
        for (const auto& [index, source] : overrides) row[static_cast<std::size_t>(index)] = evaluate(*source, mesh, e);
        const std::string problem = material.check_parameters(row.data());
        if (!problem.empty()) throw SceneError(path, fmt::format("{}: {}", where(mesh, e), problem));
        const materials::SmallStrainModuli moduli = material.small_strain_moduli(row.data());
        out.max_p_wave_modulus = std::max(out.max_p_wave_modulus, moduli.bulk + 4 * moduli.shear / 3);
        if (keep == nullptr || (*keep)[static_cast<std::size_t>(e)])
            out.rows.row(kept++) = Eigen::Map<const Eigen::RowVectorXd>(row.data(), static_cast<Eigen::Index>(row.size()));
        const double density = evaluate(sources.at("density"), mesh, e);
        if (!(density > 0))
            throw SceneError(sources.at("density").origin,
                             fmt::format("density = {} at {} must be > 0", density, where(mesh, e)));
        out.density[i] = density;
    }
    return out;
}

}  // namespace sinew::simulation
