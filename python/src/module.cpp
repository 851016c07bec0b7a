// The extension module sinew._sinew; python/sinew/__init__.py re-exports it as `sinew`.
// One binding file per library module (python/src/<module>.cpp), bound in dependency order so
// that every signature names Python types.

#include "bindings.hpp"

PYBIND11_MODULE(_sinew, m)
{
    using namespace sinew::python;
    m.doc() =
        "Sinew's C++ library for Python: meshes, materials, scenes, simulations (import sinew).";
    bind_common(m);
    bind_mesh(m);
    bind_materials(m);
    bind_scene(m);
    bind_energies(m);
    bind_simulation(m);
    bind_time_integration(m);
    bind_output(m);
}
