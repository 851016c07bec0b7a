#include <sinew/mesh/vtk_cells.hpp>

#include <cmath>

#include <fmt/format.h>

#include <sinew/common/error.hpp>
#include <sinew/common/log.hpp>

namespace sinew::mesh::detail {
namespace {

constexpr std::int64_t VTK_TETRA = 10;
constexpr std::int64_t VTK_QUADRATIC_TETRA = 24;

/// Cell types of dimension 0–2 (points, lines, polygons and their higher-order kinds): a volume
/// mesh may carry them as boundary or annotation cells, and skipping them loses no volume.
bool is_lower_dimensional(std::int64_t type)
{
    switch (type) {
    case 1: case 2: case 3: case 4: case 5: case 6: case 7: case 8: case 9:  // linear 0–2-D
    case 21: case 22: case 23: case 28: case 30: case 34: case 35: case 36: case 37:
    case 68: case 69: case 70: case 75: case 76: case 77:  // Lagrange / Bézier curves, faces
        return true;
    default:
        return false;
    }
}

std::string cell_type_name(std::int64_t type)
{
    switch (type) {
    case 11: return "voxel";
    case 12: return "hexahedron";
    case 13: return "wedge";
    case 14: return "pyramid";
    case 15: return "pentagonal prism";
    case 16: return "hexagonal prism";
    case 24: return "quadratic tetrahedron (tetra10)";
    case 25: return "quadratic hexahedron";
    case 26: return "quadratic wedge";
    case 27: return "quadratic pyramid";
    case 42: return "polyhedron";
    case 71: return "Lagrange tetrahedron";
    case 72: return "Lagrange hexahedron";
    default: return fmt::format("type {}", type);
    }
}

}  // namespace

TetMesh tets_from_vtk(const std::filesystem::path& source, Points X, const VtkCells& cells,
                      const std::vector<VtkArray>& cell_arrays, const ReadOptions& options)
{
    const std::size_t num_cells = cells.types.size();
    if (cells.offsets.size() != num_cells + 1)
        throw InputError(source, 0, fmt::format("{} cell types for {} cells", num_cells,
                                                cells.offsets.empty() ? 0 : cells.offsets.size() - 1));
    const std::int64_t nv = X.rows();
    std::vector<std::size_t> kept;  // cell index of each tet
    kept.reserve(num_cells);
    std::vector<int> corners;
    corners.reserve(4 * num_cells);
    std::size_t skipped = 0;
    std::size_t quadratic = 0;
    for (std::size_t c = 0; c < num_cells; ++c) {
        const std::int64_t type = cells.types[c];
        const std::int64_t begin = cells.offsets[c];
        if (begin < 0 || cells.offsets[c + 1] < begin ||
            cells.offsets[c + 1] > static_cast<std::int64_t>(cells.connectivity.size()))
            throw InputError(source, 0, fmt::format("cell {} has offsets {}…{} outside its connectivity "
                                                    "array of {} entries", c, begin, cells.offsets[c + 1],
                                                    cells.connectivity.size()));
        const std::int64_t size = cells.offsets[c + 1] - begin;
        if (is_lower_dimensional(type)) {
            ++skipped;
            continue;
        }
        if (type == VTK_QUADRATIC_TETRA && !options.corner_tets)
            throw InputError(source, 0,
                             fmt::format("cell {} is a quadratic tetrahedron (VTK type 24); Sinew "
                                         "simulates linear tets only (ask for the corner tets: "
                                         "`corner_tets` in a scene, --corner-tets on the command line)",
                                         c));
        if (type != VTK_TETRA && type != VTK_QUADRATIC_TETRA)
            throw InputError(source, 0,
                             fmt::format("cell {} is a {} (VTK type {}); only tetrahedra can be "
                                         "simulated (convert the mesh to tets first)",
                                         c, cell_type_name(type), type));
        const std::int64_t expected = type == VTK_TETRA ? 4 : 10;
        if (size != expected)
            throw InputError(source, 0, fmt::format("cell {} (VTK type {}) has {} vertices, not {}", c,
                                                    type, size, expected));
        quadratic += type == VTK_QUADRATIC_TETRA;
        for (int k = 0; k < 4; ++k) {
            const std::int64_t v = cells.connectivity[static_cast<std::size_t>(begin + k)];
            if (v < 0 || v >= nv)
                throw InputError(source, 0, fmt::format("cell {} uses vertex {}, but there are {} points",
                                                        c, v, nv));
            corners.push_back(static_cast<int>(v));
        }
        kept.push_back(c);
    }
    if (kept.empty())
        throw InputError(source, 0, fmt::format("the file has no tetrahedra ({} cells{})", num_cells,
                                                skipped ? ", all of dimension 0–2" : ""));
    if (skipped > 0) warn("{}: skipped {} cells of dimension 0–2 (not part of the volume)", source.string(), skipped);

    TetMesh mesh;
    mesh.T = Eigen::Map<const Tets>(corners.data(), static_cast<Eigen::Index>(kept.size()), 4);
    if (quadratic > 0) {
        // The mid-edge nodes carry no mass or stiffness in a linear mesh: drop them so outputs
        // hold only the vertices the simulation uses.
        std::vector<int> new_index(static_cast<std::size_t>(nv), -1);
        int count = 0;
        for (Eigen::Index i = 0; i < mesh.T.size(); ++i) {
            int& v = mesh.T.data()[i];
            if (new_index[v] < 0) new_index[v] = count++;
            v = new_index[v];
        }
        Points compact(count, 3);
        for (std::int64_t v = 0; v < nv; ++v)
            if (new_index[v] >= 0) compact.row(new_index[v]) = X.row(v);
        X = std::move(compact);
        info("{}: took the corner tets of {} quadratic tetrahedra ({} of {} nodes kept)", source.string(),
             quadratic, count, nv);
    }
    mesh.X = std::move(X);

    for (const VtkArray& array : cell_arrays) {
        if (array.components != 1) continue;
        if (array.values.size() != num_cells)
            throw InputError(source, 0, fmt::format("cell array '{}' has {} values for {} cells", array.name,
                                                    array.values.size(), num_cells));
        VecX values(static_cast<Eigen::Index>(kept.size()));
        for (std::size_t e = 0; e < kept.size(); ++e) values[static_cast<Eigen::Index>(e)] = array.values[kept[e]];
        mesh.cell_data[array.name] = std::move(values);
    }
    std::string region_name = options.region_array;
    if (region_name.empty()) {
        for (const char* name : {"region", "RegionId", "gmsh:physical", "CellEntityIds", "MaterialIds", "medit:ref"})
            if (mesh.cell_data.count(name)) {
                region_name = name;
                break;
            }
    } else if (!mesh.cell_data.count(region_name)) {
        std::string names;
        for (const auto& [name, values] : mesh.cell_data) names += (names.empty() ? "'" : ", '") + name + "'";
        throw InputError(source, 0, fmt::format("no one-component cell array '{}' for the regions (the file "
                                                "has {})", region_name, names.empty() ? "none" : names));
    }
    if (!region_name.empty()) {
        const VecX& values = mesh.cell_data[region_name];
        mesh.region.resize(values.size());
        for (Eigen::Index e = 0; e < values.size(); ++e) {
            const double r = values[e];
            if (!(std::abs(r) < 2e9) || r != std::round(r))
                throw InputError(source, 0, fmt::format("cell array '{}' holds {} for tet {}: region tags "
                                                        "must be integers", region_name, r, e));
            mesh.region[e] = static_cast<int>(r);
        }
    }
    return mesh;
}

}  // namespace sinew::mesh::detail
