#pragma once
/// @file
/// Per-element material parameters of a scene's material entries: each quantity of an entry
/// (the Lamé pair, the model's own parameters, the density) is a constant, an expression of
/// the tet's rest centroid, a cell array of the mesh file, or a column of the entry's
/// parameter_file; this turns them into one parameter row per tet, checked per tet.
///
/// Example:
///     const ParameterFile table = read_parameter_file("stiffness.csv", mesh.num_tets());
///     BlockParameters p = block_parameters(scene.materials[0], *material, mesh, elements, &table);
///     // p.rows.row(i) is the parameter row of tet elements[i], p.density[i] its density

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <sinew/energies/elastic_energy.hpp>
#include <sinew/materials/material.hpp>
#include <sinew/mesh/tet_mesh.hpp>
#include <sinew/scene/scene.hpp>

namespace sinew::simulation {

/// Per-tet values from a parameter file: quantity name → #T values (tet order of the mesh).
struct ParameterFile {
    std::filesystem::path path;
    std::map<std::string, VecX> columns;
};

/// Reads a parameter file: a CSV table (a header row of quantity names, then one row of
/// numbers per tet; blank lines and lines starting with '#' are skipped) or a VTK file (.vtu,
/// .vtk) whose one-component cell arrays are taken by name.
/// @param num_tets  #T of the simulation mesh: the number of rows (cells) the file must have
/// Throws InputError naming the file and line (a missing file, a wrong row count, a row with
/// the wrong number of entries, a value that is not a finite number, a repeated column name).
ParameterFile read_parameter_file(const std::filesystem::path& path, int num_tets);

/// The parameter rows and densities of the tets of one material entry.
struct BlockParameters {
    /// #elements × material.num_parameters(), row i for elements[i]; with `keep`, one row per
    /// kept element, in the order of `elements`
    energies::ParameterRows rows;
    VecX density;                  ///< #elements densities (kg/m³), kept or not
    /// The largest small-strain P-wave modulus K + 4μ/3 over all the elements, kept or not
    /// (Pa): the entry's part of the model's stiffness scale.
    double max_p_wave_modulus = 0;
};

/// Evaluates a material entry on its tets. The row of a tet starts from
/// material.parameters_from_lame() of the entry's Lamé pair (E with ν, or μ with λ) when it has
/// one; the model parameters given by the entry then replace their entries. Columns of the
/// parameter file replace the scene's values of the same quantity.
/// @param assignment  the scene's material entry (its json_path names errors)
/// @param material    the entry's model
/// @param mesh        the simulation mesh on its rest shape (centroids; cell arrays)
/// @param elements    the entry's tets
/// @param file        the entry's parameter file, read (null when it has none)
/// @param keep        null to keep every element's row; else keep[e] says whether tet e's row
///                    is kept (a rank of a distributed run keeps its own). Every element is
///                    evaluated and checked either way, so every process refuses the same.
/// Throws SceneError naming the JSON path, and the tet and its centroid where a value is bad
/// (non-finite, outside the model's admissible set, a non-positive density), or when a
/// quantity is missing, given twice or unknown.
BlockParameters block_parameters(const scene::MaterialAssignment& assignment, const materials::Material& material,
                                 const mesh::TetMesh& mesh, const std::vector<int>& elements,
                                 const ParameterFile* file, const std::vector<bool>* keep = nullptr);

/// A per-tet field of the material parameters, for output: #T values, NaN on tets whose model
/// has no such parameter.
struct ParameterField {
    std::string name;
    VecX values;
};

}  // namespace sinew::simulation
