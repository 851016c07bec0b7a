#pragma once
/// @file
/// Probe measurements of a soft body (docs/fitting.md): a JSON file listing, per measurement,
/// the probe's contact point and direction, its imposed displacement and/or measured force,
/// and a CSV of tracked surface markers located on the rest mesh.

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <sinew/common/types.hpp>

namespace sinew::fitting {

/// A tracked marker: a point of the rest mesh and where it was seen in the deformed body.
struct Marker {
    std::string id;
    int tet = -1;                                  ///< tet holding the marker on the rest mesh
    std::array<double, 4> barycentric{0, 0, 0, 0}; ///< its coordinates in that tet (sum 1)
    std::optional<Vec3> rest;                      ///< the rest position, when the file gave one
    Vec3 measured = Vec3::Zero();                  ///< measured deformed position
    double sigma = 0;                              ///< standard deviation of each coordinate (> 0)
    long line = 0;                                 ///< line of the CSV it came from (messages)
};

/// One probe measurement. The probe touches the rest surface at `contact`; every vertex within
/// `radius` of it is the probe's footprint. With a displacement, the footprint moves rigidly by
/// displacement·direction (a prescribed-displacement BC) and the probe's force, when measured,
/// is the reaction along `direction`; with only a force, the force·direction is shared equally
/// by the footprint's vertices (a force BC).
struct Measurement {
    std::string name;
    Vec3 contact = Vec3::Zero();
    double radius = 0;
    Vec3 direction = Vec3::UnitX();      ///< unit vector (normalized on reading)
    std::optional<double> displacement;  ///< imposed displacement along direction (length)
    std::optional<double> force;         ///< measured force along direction (N)
    double force_sigma = 0;              ///< its standard deviation (N); > 0 when force is set
    std::filesystem::path markers_file;  ///< absolute
    std::vector<Marker> markers;
    std::string json_path;               ///< e.g. "/measurements/2", for messages
};

struct MeasurementSet {
    std::filesystem::path source;
    std::vector<Measurement> measurements;
};

/// Reads a measurement file and the marker CSVs it names (relative to the JSON file's folder).
/// Throws InputError naming the file and line (CSV) or the file and JSON path (JSON) of the
/// first problem: unknown keys, wrong types, a direction of zero length, a measurement with
/// neither displacement nor force, σ ≤ 0, missing columns, non-numeric cells.
MeasurementSet read_measurements(const std::filesystem::path& path);

/// Writes `set` as `directory`/measurements.json with one markers_NNN.csv per measurement
/// (atomically; the folder is created). Markers are written with tet and barycentric
/// coordinates.
void write_measurements(const std::filesystem::path& directory, const MeasurementSet& set);

/// Locates rest position p in the mesh: the tet whose smallest barycentric coordinate of p is
/// largest (p inside it when that is ≥ 0). Returns the tet and p's coordinates in it.
/// @param X  #V×3 rest positions;  @param T  #T×4 tets
std::pair<int, std::array<double, 4>> locate(const Points& X, const Tets& T, const Vec3& p);

/// Fills in tet and barycentric coordinates of markers given by rest position and checks the
/// others against the mesh. Throws InputError naming the CSV line of a tet index out of range,
/// barycentric coordinates that do not sum to 1 or lie outside [−0.01, 1.01], or a rest position
/// farther than 1 % of the bounding-box diagonal from the mesh.
void attach_markers(const Points& X, const Tets& T, MeasurementSet& set);

}  // namespace sinew::fitting
