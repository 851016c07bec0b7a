"""Type stubs of sinew._sinew, the extension module behind `import sinew`.

Arrays are NumPy float64 unless said otherwise; n = vertices, m = tets, k = free DOFs.
"""

import enum
import os
from typing import Any, Callable, Dict, List, Optional, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

ArrayLike = npt.ArrayLike
FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.int32]
BoolArray = npt.NDArray[np.bool_]
PathLike = Union[str, "os.PathLike[str]"]
#: A scipy.sparse.csc_matrix, or (data, indices, indptr) when SciPy is absent.
SparseMatrix = Any
Projection = Union["PsdProjection", str]

# --- common ---------------------------------------------------------------------------------

class Error(RuntimeError):
    """Base of every error the library raises on purpose; the message is the library's."""

class InputError(Error, ValueError):
    """Bad input read from a file: '<file>:<line>: <problem>'."""

    file: str
    line: int
    problem: str

class SceneError(Error, ValueError):
    """A bad value in a scene: '<source>: <json path>: <problem>'."""

    json_path: str
    problem: str

def set_log_level(level: str) -> None:
    """Drop library messages below 'debug', 'info' or 'warning' (logger 'sinew')."""

def log_level() -> str:
    """The current library log level."""

def max_threads() -> int:
    """Threads Sinew's element loops use now."""

# --- mesh -----------------------------------------------------------------------------------

class TetMesh:
    """A linear tetrahedral mesh in its rest configuration (validated)."""

    def __init__(self, X: ArrayLike, T: ArrayLike, region: Optional[ArrayLike] = None,
                 region_names: Dict[int, str] = ...) -> None:
        """Make a mesh from (n, 3) X and (m, 4) T and validate it; raises InputError."""
    @property
    def X(self) -> FloatArray:
        """(n, 3) rest positions (read-only view)."""
    @property
    def T(self) -> IntArray:
        """(m, 4) tets, 0-based (read-only view)."""
    @property
    def region(self) -> IntArray:
        """(m,) region tag per tet."""
    @property
    def region_names(self) -> Dict[int, str]:
        """Region tag -> name, where the file gives them."""
    @property
    def num_vertices(self) -> int:
        """n."""
    @property
    def num_tets(self) -> int:
        """m."""
    def statistics(self) -> Dict[str, Any]:
        """Counts, bounding box, volumes, quality and regions."""
    def boundary_faces(self) -> IntArray:
        """(f, 3) outward boundary triangles."""

def read_mesh(path: PathLike) -> TetMesh:
    """Read a .mesh, .msh, .node or .ele file and validate it; raises InputError."""

def supported_mesh_formats() -> List[Tuple[str, str]]:
    """[(extension, format), ...] that read_mesh understands."""

def box_mesh(min_corner: ArrayLike, max_corner: ArrayLike, cells: ArrayLike) -> TetMesh:
    """Structured 6-tets-per-cube mesh of a box; raises Error on bad arguments."""

def boundary_faces(T: ArrayLike) -> IntArray:
    """(f, 3) outward boundary triangles of (m, 4) tets."""

def mesh_statistics(mesh: TetMesh) -> Dict[str, Any]:
    """The statistics of a mesh (TetMesh.statistics)."""

def write_medit(path: PathLike, mesh: TetMesh) -> None:
    """Write an ASCII MEDIT .mesh file, atomically."""

# --- materials ------------------------------------------------------------------------------

class PsdProjection(enum.Enum):
    """How a Hessian is made positive semi-definite."""

    NONE = 0
    CLAMP = 1
    ABS = 2

class Material:
    """A hyperelastic model: psi, P = dpsi/dF, d2psi_dF2 (vec(F) column-major)."""

    def __init__(self, name: str) -> None:
        """The model registered under `name`; raises Error if unknown."""
    @property
    def name(self) -> str:
        """Registry name."""
    @property
    def description(self) -> str:
        """The energy density formula, in one line."""
    @property
    def parameter_names(self) -> List[str]:
        """Names of the parameters, in row order."""
    @property
    def num_parameters(self) -> int:
        """k, the length of a parameter row."""
    @property
    def tolerates_inversion(self) -> bool:
        """True if psi stays finite for det F <= 0."""
    @property
    def normalized_at_rest(self) -> bool:
        """True if psi(I) = 0 and P(I) = 0."""
    @property
    def has_analytic_projection(self) -> bool:
        """True if the PSD projection is closed-form."""
    def parameters_from_lame(self, mu: float, lambda_: float) -> FloatArray:
        """The parameter row matching Lame (mu, lambda) in the small-strain limit."""
    def parameters_from_young_poisson(self, youngs_modulus: float,
                                      poisson_ratio: float) -> FloatArray:
        """The parameter row matching (E, nu); raises Error on bad values."""
    def small_strain_moduli(self, parameters: ArrayLike) -> Dict[str, float]:
        """{'shear': G, 'bulk': K} of the small-strain limit."""
    def check_parameters(self, parameters: ArrayLike) -> str:
        """'' if admissible, else the problem."""
    def psi(self, F: ArrayLike, parameters: ArrayLike) -> Union[float, FloatArray]:
        """Energy density of (3, 3) or (n, 3, 3) F: float or (n,)."""
    def P(self, F: ArrayLike, parameters: ArrayLike) -> FloatArray:
        """First Piola-Kirchhoff stress: (3, 3) or (n, 3, 3)."""
    def d2psi_dF2(self, F: ArrayLike, parameters: ArrayLike,
                  projection: Projection = "none") -> FloatArray:
        """H[i + 3j, k + 3l] = d2psi / dF_ij dF_kl: (9, 9) or (n, 9, 9)."""
    def evaluate(self, F: ArrayLike, parameters: ArrayLike, projection: Projection = "none"
                 ) -> Tuple[Union[float, FloatArray], FloatArray, FloatArray]:
        """(psi, P, d2psi_dF2) in one batched call."""
    def hessian_eigensystem(self, F: ArrayLike,
                            parameters: ArrayLike) -> Optional[Tuple[FloatArray, FloatArray]]:
        """(eigenvalues (9,), eigenvectors (9, 9)) at one F, or None."""

def available_materials() -> List[str]:
    """Names accepted by Material()."""

def make_material(name: str) -> Material:
    """The same as Material(name)."""

def lame_from_young_poisson(youngs_modulus: float, poisson_ratio: float) -> Tuple[float, float]:
    """(mu, lambda) of (E, nu)."""

def young_poisson_from_lame(mu: float, lambda_: float) -> Tuple[float, float]:
    """(E, nu) of (mu, lambda)."""

def project_psd(H: ArrayLike, projection: Projection = "clamp") -> FloatArray:
    """PSD projection of (9, 9) or (n, 9, 9) symmetric matrices."""

# --- scene ----------------------------------------------------------------------------------

class Scene:
    """A validated scene."""

    @property
    def name(self) -> str:
        """The scene's name."""
    @property
    def source(self) -> str:
        """The scene file, or ''."""
    @property
    def integrator(self) -> str:
        """Time integrator name."""
    @property
    def dt(self) -> float:
        """Time step (s)."""
    @property
    def duration(self) -> float:
        """Simulated duration (s)."""
    @property
    def frame_dt(self) -> float:
        """Time between frames (s); 0: every step."""
    @property
    def gravity(self) -> Tuple[float, float, float]:
        """Acceleration of gravity (m/s^2)."""
    @property
    def threads(self) -> int:
        """Threads for element loops (0: all)."""
    @property
    def output_directory(self) -> str:
        """The scene's output folder."""
    @property
    def num_materials(self) -> int:
        """Number of material assignments."""
    def to_dict(self, complete: bool = True) -> Dict[str, Any]:
        """The scene as a dict, defaults filled in unless complete=False."""

def load_scene(path: PathLike) -> Scene:
    """Read and validate a scene file; raises InputError or SceneError."""

def scene_from_dict(d: Dict[str, Any], source: PathLike = "") -> Scene:
    """Validate a scene dict; raises SceneError."""

def scene_from_json(text: str, source: str = "<string>") -> Scene:
    """Parse and validate JSON text; raises InputError or SceneError."""

def complete_scene(d: Dict[str, Any]) -> Dict[str, Any]:
    """The scene dict with every default filled in."""

def scene_reference() -> str:
    """The scene file reference (Markdown)."""

# --- energies -------------------------------------------------------------------------------

class SpringHandles:
    """Zero-rest-length springs pulling vertices toward targets."""

    def attach(self, vertex: int, target: ArrayLike, stiffness: float) -> int:
        """Attach a spring; returns its id."""
    def move(self, id: int, target: ArrayLike) -> None:
        """Move a handle's target."""
    def release(self, id: int) -> None:
        """Remove a handle."""
    @property
    def handles(self) -> Dict[int, Dict[str, Any]]:
        """{id: {'vertex', 'target', 'stiffness'}}."""
    def energy(self) -> float:
        """Spring energy at the current positions (J)."""
    def __len__(self) -> int: ...
    def __contains__(self, id: int) -> bool: ...

class NodalForces:
    """Constant nodal forces, V_f = -sum f_i . x_i."""

    @property
    def forces(self) -> FloatArray:
        """(n, 3) forces (N), a copy."""
    def add_force(self, vertex: int, force: ArrayLike) -> None:
        """Add to one vertex's force."""
    def set_force(self, vertex: int, force: ArrayLike) -> None:
        """Set one vertex's force."""
    def set_forces(self, forces: ArrayLike) -> None:
        """Set every force from an (n, 3) array."""
    def clear(self) -> None:
        """Zero every force."""
    def energy(self) -> float:
        """Load potential at the current positions (J)."""

# --- simulation -----------------------------------------------------------------------------

class Model:
    """The discretized body of a simulation."""

    @property
    def mesh(self) -> TetMesh:
        """The rest mesh (a copy)."""
    @property
    def boundary(self) -> IntArray:
        """(f, 3) outward boundary triangles."""
    @property
    def rest_positions(self) -> FloatArray:
        """(n, 3) rest positions (read-only view)."""
    @property
    def num_vertices(self) -> int:
        """n."""
    @property
    def num_tets(self) -> int:
        """m."""
    @property
    def vertex_masses(self) -> FloatArray:
        """(n,) lumped masses (kg)."""
    @property
    def total_mass(self) -> float:
        """Mass of the body (kg)."""
    @property
    def density(self) -> FloatArray:
        """(m,) densities (kg/m^3)."""
    @property
    def material_of_element(self) -> IntArray:
        """(m,) material index per tet."""
    @property
    def num_free_dofs(self) -> int:
        """k."""
    @property
    def fixed_dofs(self) -> BoolArray:
        """(n, 3) True where fixed or prescribed."""
    @property
    def free_dofs(self) -> IntArray:
        """(k,) full indices of the free DOFs."""
    @property
    def length_scale(self) -> float:
        """Rest bounding-box diagonal (m)."""
    @property
    def potential_terms(self) -> List[str]:
        """Names of the terms of V."""
    @property
    def handles(self) -> SpringHandles:
        """The spring handles."""
    @property
    def nodal_forces(self) -> NodalForces:
        """The nodal forces."""
    def restrict_to_free(self, a: ArrayLike) -> FloatArray:
        """(k,) free entries of an (n, 3) array."""
    def scatter_free(self, free: ArrayLike, full: Optional[ArrayLike] = None) -> FloatArray:
        """(n, 3) array with the free entries from `free`."""
    def prescribe(self, t: float, q: Optional[ArrayLike] = None) -> FloatArray:
        """Copy of q with fixed/prescribed coordinates at time t."""
    def potential_energy(self, x: Optional[ArrayLike] = None) -> float:
        """V(x) (J)."""
    def term_values(self, x: Optional[ArrayLike] = None) -> Dict[str, float]:
        """Each term of V at x."""
    def potential_gradient(self, x: Optional[ArrayLike] = None) -> FloatArray:
        """(n, 3) dV/dx."""
    def potential_hessian(self, x: Optional[ArrayLike] = None, projection: Projection = "none",
                          full: bool = True) -> SparseMatrix:
        """d2V/dx2 on the free DOFs (k, k)."""
    def energy_densities(self, x: Optional[ArrayLike] = None) -> FloatArray:
        """(m,) psi per tet."""
    def stresses(self, x: Optional[ArrayLike] = None) -> FloatArray:
        """(m, 3, 3) P per tet."""
    def deformation_gradients(self, x: Optional[ArrayLike] = None) -> FloatArray:
        """(m, 3, 3) F per tet."""
    def kinetic_energy(self, v: Optional[ArrayLike] = None) -> float:
        """1/2 v^T M v (J)."""
    def mass_matrix(self, full: bool = True) -> SparseMatrix:
        """M on the free DOFs (k, k)."""

class Simulation:
    """A scene being simulated: model, integrator, state."""

    def __init__(self, scene: Union[Scene, Dict[str, Any], PathLike]) -> None:
        """Build from a Scene, a scene dict or a scene file; raises SceneError/InputError."""
    @property
    def scene(self) -> Scene:
        """The scene (a copy)."""
    @property
    def model(self) -> Model:
        """The model."""
    q: FloatArray
    """(n, 3) positions, a read-write view updated in place by every step."""
    v: FloatArray
    """(n, 3) velocities, a read-write view like q."""
    positions: FloatArray
    """The same array as q."""
    velocities: FloatArray
    """The same array as v."""
    time: float
    """Simulated time (s)."""
    @property
    def dt(self) -> float:
        """Time step (s)."""
    @property
    def num_steps(self) -> int:
        """Steps of the scene's duration."""
    @property
    def steps_per_frame(self) -> int:
        """frame_dt / dt."""
    @property
    def steps_taken(self) -> int:
        """Steps taken so far."""
    @property
    def integrator(self) -> str:
        """The integrator's name."""
    @property
    def is_implicit(self) -> bool:
        """True for the implicit schemes."""
    @property
    def order(self) -> int:
        """Order of accuracy in time (0 for quasi_static)."""
    def step(self) -> Dict[str, Any]:
        """One step; its stats as a dict."""
    def run(self, frames: Optional[int] = None,
            callback: Optional[Callable[[Dict[str, Any]], None]] = None,
            output_directory: Optional[PathLike] = None) -> Dict[str, Any]:
        """Run frames (to the end when None), calling callback(progress) per frame."""
    def stats(self) -> List[Dict[str, Any]]:
        """One dict per step taken (stats.csv's columns)."""
    def energies(self) -> Dict[str, float]:
        """kinetic, each term of V, potential and total (J)."""
    def set_load_scale(self, scale: float) -> None:
        """Scale gravity and nodal forces."""
    def set_boundary_conditions(self, fixed: Optional[List[Dict[str, Any]]] = None,
                                prescribed: Optional[List[Dict[str, Any]]] = None) -> None:
        """Replace the scene's fixed and/or prescribed entries (model rebuilt, state kept)."""
    def write_frame(self, directory: PathLike, index: int) -> None:
        """Write the current state as frame `index`."""
    def write_stats(self, path: PathLike) -> None:
        """Write the stats of every step as CSV."""
    def incremental_potential(self, q0: Optional[ArrayLike] = None,
                              v_tilde: Optional[ArrayLike] = None,
                              c: Optional[float] = None, w: float = 1.0,
                              q_target: Optional[ArrayLike] = None) -> "IncrementalPotential":
        """Backward Euler's step objective at the current state (by default)."""
    def static_potential(self, q_fixed: Optional[ArrayLike] = None) -> "StaticPotential":
        """V over the free positions."""

# --- time_integration -----------------------------------------------------------------------

def available_integrators() -> List[str]:
    """backward_euler, bdf2, newmark, implicit_midpoint, quasi_static, forward_euler, ..."""

class IncrementalPotential:
    """E(v) = 1/2 (v - v_tilde)^T M (v - v_tilde) + w V(q0 + c v) over free velocities."""

    def __init__(self, simulation: Simulation, q0: Optional[ArrayLike] = None,
                 v_tilde: Optional[ArrayLike] = None, c: Optional[float] = None, w: float = 1.0,
                 q_target: Optional[ArrayLike] = None) -> None:
        """Defaults: Backward Euler at the simulation's current state."""
    @property
    def num_variables(self) -> int:
        """k."""
    @property
    def c(self) -> float:
        """dx/dv (s)."""
    @property
    def w(self) -> float:
        """Weight of V."""
    def initial_guess(self) -> FloatArray:
        """(k,) free entries of v_tilde."""
    def full_velocity(self, v: ArrayLike) -> FloatArray:
        """(n, 3) velocities for free velocities v."""
    def positions(self, v: ArrayLike) -> FloatArray:
        """(n, 3) positions q0 + c v."""
    def value(self, x: ArrayLike) -> float:
        """E at x (k,)."""
    def gradient(self, x: ArrayLike) -> FloatArray:
        """(k,) gradient."""
    def hessian(self, x: ArrayLike, projected: bool = False, full: bool = True) -> SparseMatrix:
        """(k, k) Hessian."""
    def stopping_measure(self, x: ArrayLike, g: Optional[ArrayLike] = None) -> float:
        """Dimensionless residual r(g)."""
    def max_step_size(self, x: ArrayLike, dx: ArrayLike) -> float:
        """Largest admissible alpha <= 1."""
    def value_scale(self, x: ArrayLike) -> float:
        """Magnitude for round-off judgments."""

class StaticPotential:
    """V over the free positions, the fixed DOFs held."""

    def __init__(self, simulation: Simulation, q_fixed: Optional[ArrayLike] = None) -> None:
        """q_fixed defaults to the current positions."""
    @property
    def num_variables(self) -> int:
        """k."""
    def initial_guess(self) -> FloatArray:
        """(k,) free entries of q_fixed."""
    def positions(self, x: ArrayLike) -> FloatArray:
        """(n, 3) positions for free positions x."""
    def value(self, x: ArrayLike) -> float:
        """V at x (k,)."""
    def gradient(self, x: ArrayLike) -> FloatArray:
        """(k,) gradient."""
    def hessian(self, x: ArrayLike, projected: bool = False, full: bool = True) -> SparseMatrix:
        """(k, k) Hessian."""
    def stopping_measure(self, x: ArrayLike, g: Optional[ArrayLike] = None) -> float:
        """Dimensionless residual r(g)."""
    def max_step_size(self, x: ArrayLike, dx: ArrayLike) -> float:
        """Largest admissible alpha <= 1."""
    def value_scale(self, x: ArrayLike) -> float:
        """Magnitude for round-off judgments."""

# --- output ---------------------------------------------------------------------------------

def write_vtu(path: PathLike, x: ArrayLike, T: ArrayLike,
              point_fields: Optional[Dict[str, ArrayLike]] = None,
              cell_fields: Optional[Dict[str, ArrayLike]] = None,
              cell_int_fields: Optional[Dict[str, ArrayLike]] = None) -> None:
    """Write a binary .vtu of a tet mesh with fields, atomically."""

def write_pvd(path: PathLike, frames: List[Tuple[float, str]]) -> None:
    """Write a ParaView .pvd collection of (time, file) frames."""

def write_obj(path: PathLike, x: ArrayLike, F: ArrayLike) -> None:
    """Write the triangles F over x as Wavefront OBJ, atomically."""
