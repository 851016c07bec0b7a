"""Sinew for Python: nonlinear, heterogeneous soft solids with the finite element method.

The bindings mirror the C++ library (src/sinew/), one name per library type or function:
meshes (TetMesh, read_mesh, box_mesh), materials (Material: psi, P, d2psi_dF2 on arrays of
F), scenes (load_scene, scene_from_dict, scene_from_json), the simulation (Simulation: step,
run, q and v as NumPy arrays, stats, spring handles, nodal forces, boundary conditions), the
step objectives (IncrementalPotential, StaticPotential: value, gradient, sparse Hessian) and
the writers (write_vtu, write_obj, write_medit).

Example:

    import sinew
    sim = sinew.Simulation("examples/01_cantilever/scene.json")
    report = sim.step()                # {'iterations': 3, 'residual': 1e-10, ...}
    sim.q[:, 1].min()                  # the beam's lowest point, a view of the state
    sim.run(frames=10, output_directory="results/python")

Errors from the library arrive as sinew.Error (a RuntimeError) or its subclasses
sinew.InputError and sinew.SceneError (also ValueErrors), with the library's message.
Library warnings go to the logging module's "sinew" logger. See python/README.md.
"""

import sys as _sys

try:
    import numpy as _numpy  # noqa: F401  (the extension hands out NumPy arrays)
except ImportError as _error:  # pragma: no cover - depends on the interpreter
    raise ImportError(
        f"sinew needs NumPy, which this interpreter ({_sys.executable}) cannot import. "
        "Use Debian's /usr/bin/python3, for which apt's python3-numpy is installed "
        "(scripts/install-dependencies.sh)") from _error

try:
    from . import _sinew
except ImportError as _error:  # pragma: no cover - depends on the interpreter
    import os as _os

    _built = sorted(name for name in _os.listdir(_os.path.dirname(__file__))
                    if name.startswith("_sinew."))
    raise ImportError(
        f"sinew's extension module does not load in {_sys.executable} "
        f"(Python {_sys.version.split()[0]}): {_error}. Files here: {', '.join(_built) or 'none'}; "
        "the extension only loads in the Python version it was built for (Debian's "
        "/usr/bin/python3 with the default build)") from _error

from ._sinew import (  # noqa: E402
    Error,
    IncrementalPotential,
    InputError,
    Material,
    Model,
    NodalForces,
    PsdProjection,
    Scene,
    SceneError,
    Simulation,
    SpringHandles,
    StaticPotential,
    TetMesh,
    __version__,
    available_integrators,
    available_materials,
    box_mesh,
    boundary_faces,
    complete_scene,
    lame_from_young_poisson,
    load_scene,
    log_level,
    make_material,
    max_threads,
    mesh_statistics,
    project_psd,
    read_mesh,
    scene_from_dict,
    scene_from_json,
    scene_reference,
    set_log_level,
    supported_mesh_formats,
    write_medit,
    write_obj,
    write_pvd,
    write_vtu,
    young_poisson_from_lame,
)

__all__ = [
    "Error",
    "IncrementalPotential",
    "InputError",
    "Material",
    "Model",
    "NodalForces",
    "PsdProjection",
    "Scene",
    "SceneError",
    "Simulation",
    "SpringHandles",
    "StaticPotential",
    "TetMesh",
    "__version__",
    "available_integrators",
    "available_materials",
    "box_mesh",
    "boundary_faces",
    "complete_scene",
    "lame_from_young_poisson",
    "load_scene",
    "log_level",
    "make_material",
    "max_threads",
    "mesh_statistics",
    "project_psd",
    "read_mesh",
    "scene_from_dict",
    "scene_from_json",
    "scene_reference",
    "set_log_level",
    "supported_mesh_formats",
    "write_medit",
    "write_obj",
    "write_pvd",
    "write_vtu",
    "young_poisson_from_lame",
]
