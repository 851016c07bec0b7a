#pragma once
/// @file
/// A scene as plain structs: what to simulate and how. Built from JSON by load_scene(); nothing
/// below this module sees JSON. Every entry remembers its JSON path so later checks (a selector
/// that selects nothing, a region that does not exist) can name it.

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <sinew/common/types.hpp>
#include <sinew/fem/mass_matrix.hpp>
#include <sinew/materials/material.hpp>
#include <sinew/time_integration/time_integrator.hpp>

namespace sinew::scene {

/// The built-in structured box mesh.
struct BoxMesh {
    Vec3 min_corner;
    Vec3 max_corner;
    Vec3i cells;
};

struct MeshSource {
    std::optional<std::filesystem::path> file;  ///< absolute, or relative to the scene file
    std::optional<BoxMesh> box;
    double scale = 1.0;                         ///< applied first
    Vec3 rotation_axis = Vec3::UnitZ();         ///< then a rotation about the origin
    double rotation_degrees = 0;
    Vec3 translate = Vec3::Zero();              ///< then a translation
    /// Reading options: quadratic tets, the VTK region array, surface meshing (see below).
    bool corner_tets = false;                   ///< quadratic tets → their corner tets
    std::string region_array;                   ///< VTK cell array of region tags ("": by name)
    /// A surface file (.obj, .off, .stl, .ply) is tetrahedralized on load (TetGen's controls).
    struct Tetrahedralize {
        double max_radius_edge_ratio = 1.5;
        double min_dihedral_degrees = 0;
        double max_volume = 0;                  ///< in the file's units (before `scale`)
        bool preserve_surface = false;
        double weld_tolerance = 1e-7;           ///< fraction of the bounding-box diagonal
        std::filesystem::path cache_directory;  ///< "" : no cache
    } tetrahedralize;
};

/// A set of vertices (for boundary conditions and loads) or of elements (for materials),
/// chosen on the rest shape. Elements are selected by their centroid.
struct Selector {
    enum class Kind { ALL, BOX, SPHERE, HALF_SPACE, SIDE, REGIONS, INDICES };
    Kind kind = Kind::ALL;
    Vec3 a = Vec3::Zero();  ///< BOX: min corner; SPHERE: centre; HALF_SPACE: a point on the plane
    Vec3 b = Vec3::Zero();  ///< BOX: max corner; HALF_SPACE: outward normal (selects (X − a)·b ≤ 0)
    double radius = 0;      ///< SPHERE
    int axis = 0;           ///< SIDE: 0, 1, 2 for x, y, z
    bool max_side = false;  ///< SIDE: the +axis side of the bounding box (else −axis)
    double tolerance = 0;   ///< SIDE: distance from the side, relative to the bounding-box diagonal
    std::vector<int> region_tags;            ///< REGIONS, by tag
    std::vector<std::string> region_names;   ///< REGIONS, by name
    std::vector<int> indices;                ///< INDICES (vertex or element indices)
    std::string json_path;                   ///< where it was written, for messages
};

/// A per-element quantity of a material entry, evaluated on each of its tets.
struct ScalarField {
    enum class Kind {
        CONSTANT,    ///< `value` everywhere
        EXPRESSION,  ///< `text` is a muParser expression of the rest centroid x, y, z
        CELL_DATA,   ///< `text` names a one-component cell array of the mesh file
        VALUES,      ///< `values` holds one value per tet of the mesh (set by programs, not JSON)
    };
    Kind kind = Kind::CONSTANT;
    double value = 0;
    std::string text;
    std::string json_path;  ///< where it was written, for messages
    std::shared_ptr<const VecX> values;  ///< VALUES: #T values in the mesh's tet order (shared by copies)
};

struct MaterialAssignment {
    std::string model;                          ///< materials::available_materials()
    std::optional<ScalarField> youngs_modulus;  ///< with poisson_ratio, or
    std::optional<ScalarField> poisson_ratio;
    std::optional<ScalarField> mu;              ///< with lambda (the Lamé pair)
    std::optional<ScalarField> lambda;
    /// The model's own parameters by name, overriding the row the Lamé pair gives.
    std::vector<std::pair<std::string, ScalarField>> parameters;
    /// Per-element values by quantity name: a CSV table or a VTK file's cell arrays (absolute,
    /// or relative to the scene file).
    std::optional<std::filesystem::path> parameter_file;
    ScalarField density{ScalarField::Kind::CONSTANT, 1000, {}, {}, {}};
    Selector elements;                          ///< later assignments override earlier ones
    std::string json_path;
};

/// Rayleigh damping: the force −(αM + βK)v, K the stiffness at the start of each step.
struct DampingSettings {
    double mass = 0;       ///< α (1/s)
    double stiffness = 0;  ///< β (s)
};

struct FixedCondition {
    Selector vertices;
    std::array<bool, 3> axes{true, true, true};  ///< which coordinates are fixed
};

/// A rigid motion keyframe of prescribed vertices, relative to their rest positions.
struct Keyframe {
    double time = 0;
    Vec3 translation = Vec3::Zero();
    Vec3 rotation_axis = Vec3::UnitZ();
    double rotation_degrees = 0;
};

struct PrescribedMotion {
    Selector vertices;
    Vec3 center = Vec3::Zero();       ///< centre of rotation
    std::vector<Keyframe> keyframes;  ///< increasing times; linear interpolation, held after
    std::array<bool, 3> axes{true, true, true};  ///< coordinates that follow the motion (others free)
    std::string json_path;
};

struct NodalForce {
    Selector vertices;
    Vec3 force = Vec3::Zero();  ///< total force (N), shared equally by the selected vertices
};

/// Where a scripted spring's target is at a time (linear in between, held after the last).
struct TargetKeyframe {
    double time = 0;
    Vec3 target = Vec3::Zero();
};

struct Spring {
    Selector vertices;  ///< each selected vertex gets its own spring
    Vec3 target = Vec3::Zero();  ///< absolute target, or offset from rest when `relative`
    bool relative = false;
    double stiffness = 0;  ///< N/m per spring
    /// A scripted drag: the target (absolute, or offset when `relative`) moves along these.
    std::vector<TargetKeyframe> keyframes;
    double release_time = -1;  ///< the spring is removed from this time on (< 0: never)
};

/// A kinematic obstacle for contact.
struct ObstacleSpec {
    enum class Kind { PLANE, SPHERE, BOX, MESH };
    Kind kind = Kind::PLANE;
    Vec3 a = Vec3::Zero();  ///< PLANE: a point; SPHERE: centre; BOX: min corner
    Vec3 b = Vec3::Zero();  ///< PLANE: normal into free space; BOX: max corner
    double radius = 0;      ///< SPHERE
    std::filesystem::path file;  ///< MESH: a surface or tet mesh (its boundary is used)
    double scale = 1;            ///< MESH: uniform scale of the file's coordinates
    double friction = 0;         ///< Coulomb coefficient μ
    Vec3 center = Vec3::Zero();  ///< centre of rotation of the keyframes
    std::vector<Keyframe> keyframes;  ///< rigid motion; empty: static
    std::string json_path;
};

struct ContactSettings {
    std::vector<ObstacleSpec> obstacles;
    double dhat = 1e-3;              ///< activation distance, as a fraction of the body's bounding-box diagonal
    double barrier_stiffness = 0;    ///< κ (N/m); 0: adaptive
    double epsilon_v = 1e-3;         ///< friction's sliding-velocity threshold (m/s)
};

struct TimeSettings {
    std::string integrator = "backward_euler";
    double dt = 0.01;
    double duration = 1.0;
    double frame_dt = 0;  ///< 0: one frame per step; else a multiple of dt
    fem::MassLumping mass = fem::MassLumping::LUMPED;
    /// A step that fails (or needs more than split_above_iterations iterations, or whose error
    /// estimate exceeds error_tolerance) is redone as two half steps, recursively, at most
    /// max_splits times (down to dt/2^max_splits).
    int max_splits = 4;
    int split_above_iterations = 0;  ///< 0: split on failure only
    double error_tolerance = 0;      ///< 0: no error control
    /// A step whose solve still has not converged at the deepest split: "stop" ends the run
    /// with a diagnostic and a checkpoint of the last good state; "continue" keeps its last
    /// iterate, warns and goes on.
    std::string on_not_converged = "stop";
    /// Wall-clock budget of a run (s): past it the run stops at the next step with a
    /// checkpoint it can be resumed from; 0: none.
    double max_wall_seconds = 0;
};

struct OutputSettings {
    std::filesystem::path directory = "results";  ///< relative to the working directory
    bool vtu = true;
    bool obj = true;
    bool stats = true;
    bool msh = false;    ///< per-frame Gmsh .msh of the deformed mesh
    bool medit = false;  ///< per-frame MEDIT .mesh of the deformed mesh
    bool pc2 = false;    ///< Blender point caches (surface.pc2, display.pc2) of the OBJ sequences
    /// An embedded display surface (absolute, or relative to the scene file), moved with the
    /// tets by barycentric coordinates and written per frame as display_NNNNN.obj.
    std::optional<std::filesystem::path> display;
    int checkpoint_every = 0;  ///< frames between checkpoints (0: only on SIGINT/SIGTERM)
    /// How the .vtu frames of a distributed run are written: "gather" (rank 0 writes each
    /// frame whole) or "pieces" (each rank writes its elements, rank 0 a .pvtu naming them;
    /// one piece on one process).
    std::string distributed_frames = "gather";
    /// Pictures rendered as the run goes (`sinew run --render` asks for the defaults).
    struct Render {
        std::string field = "displacement";  ///< displacement, energy_density, J or region
        int width = 1280;
        int height = 720;
        std::filesystem::path directory = "frames";  ///< relative to the output folder
        /// An MP4 of the frames, relative to the output folder, encoded when the run ends
        /// (with ffmpeg; without it a warning); empty: none.
        std::filesystem::path video = "frames.mp4";
    };
    std::optional<Render> render;  ///< set when the scene's output has a "render" block
};

/// How `sinew fit` parametrizes the Young's moduli it fits (docs/fitting.md); the fit
/// command's options override these.
struct FitSettings {
    std::string parameters = "per_region";  ///< per_region, homogeneous or per_element
    /// per_element: the material entries whose tets get one parameter each (all when empty);
    /// the other entries get one parameter each.
    std::vector<int> elements_of;
    double smoothness = 1.0;     ///< β of the smoothness term (per_element)
    double prior = 1e-3;         ///< α of the prior toward the initial moduli (per_element)
    int max_parameters = 4000;   ///< per_element: refuse more (the dense Gauss–Newton matrices)
    bool poisson_ratio = false;  ///< also fit one Poisson's ratio shared by the fitted materials
};

struct Scene {
    std::filesystem::path source;  ///< the scene file ("" when built from a string)
    std::string name;
    MeshSource mesh;
    std::vector<MaterialAssignment> materials;
    std::vector<FixedCondition> fixed;
    std::vector<PrescribedMotion> prescribed;
    Vec3 gravity = Vec3(0, -9.81, 0);
    std::vector<NodalForce> forces;
    std::vector<Spring> springs;
    TimeSettings time;
    DampingSettings damping;
    time_integration::IntegratorOptions integrator_options;
    materials::PsdProjection projection = materials::PsdProjection::CLAMP;
    bool project_on_demand = true;
    /// False: the model builds no Hessian pattern of the whole body, only its DOF map (the
    /// distributed path, whose ranks assemble their shares of the Hessian; set by
    /// distributed::prepare_scene, not read from the scene file).
    bool whole_body_hessian = true;
    /// solver.petsc_options: PETSc options for the distributed path's KSP ("" for none).
    std::string petsc_options;
    /// solver.partitioner: how the distributed path spreads the elements over the ranks, "rcb"
    /// (recursive coordinate bisection) or "petsc" (PETSc's MatPartitioning of the element
    /// graph, PT-Scotch where PETSc has it).
    std::string partitioner = "rcb";
    ContactSettings contact;
    OutputSettings output;
    FitSettings fit;
    int threads = 0;  ///< 0: all cores
};

}  // namespace sinew::scene
