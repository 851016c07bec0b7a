# Every dependency comes from Debian's packages (see scripts/install-dependencies.sh).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(TBB REQUIRED)
find_package(CHOLMOD REQUIRED)
if(SINEW_BUILD_APP)
  find_package(CLI11 REQUIRED)
endif()
if(SINEW_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(SINEW_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()
# The Python module: Debian's pybind11 for Debian's own python3, the interpreter apt's numpy, scipy
# and pytest serve, even when another python3 comes first on PATH. Skipped, saying why, without.
set(SINEW_PYTHON_FOUND OFF)
if(SINEW_BUILD_PYTHON AND SINEW_SANITIZE)
  # A sanitized extension only loads into an interpreter started with the ASan runtime first.
  message(STATUS "Sinew: the Python module is not built with SINEW_SANITIZE")
elseif(SINEW_BUILD_PYTHON)
  if(EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The python3 the Sinew module is built for")
  endif()
  find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
  if(Python3_FOUND)
    find_package(pybind11 2.6 CONFIG QUIET)
  endif()
  if(Python3_FOUND AND pybind11_FOUND)
    set(SINEW_PYTHON_FOUND ON)
    message(STATUS "Sinew: Python module for ${Python3_EXECUTABLE} (${Python3_VERSION}), pybind11 ${pybind11_VERSION}")
  else()
    message(WARNING "Sinew: the Python module is not built: "
                    "${Python3_EXECUTABLE} with its headers (Debian: python3-dev) and pybind11 (Debian: "
                    "pybind11-dev) were not both found; scripts/install-dependencies.sh installs them "
                    "(-DSINEW_BUILD_PYTHON=OFF silences this)")
  endif()
endif()
# Pictures (the render module): OpenGL through EGL, headless on Mesa (llvmpipe without a GPU),
# and libpng. Debian: libegl-dev libgl1-mesa-dri libpng-dev; videos need the ffmpeg program.
if("render" IN_LIST SINEW_MODULES)
  find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)
  find_package(PNG REQUIRED)
endif()
# The interactive viewer (`sinew view`, app/viewer/): a GLFW window and Dear ImGui (Debian:
# libglfw3-dev libimgui-dev). Optional: without them the program is built without `sinew view`.
option(SINEW_WITH_VIEWER "Build the interactive viewer, sinew view (GLFW, Dear ImGui)" ON)
set(SINEW_VIEWER_FOUND OFF)
if(SINEW_WITH_VIEWER AND SINEW_BUILD_APP AND "render" IN_LIST SINEW_MODULES)
  find_package(glfw3 3.3 CONFIG QUIET)
  find_package(ImGui QUIET)
  if(glfw3_FOUND AND ImGui_FOUND)
    set(SINEW_VIEWER_FOUND ON)
    message(STATUS "Sinew: the viewer (sinew view) with GLFW ${glfw3_VERSION} and Dear ImGui")
  else()
    message(WARNING "Sinew: the viewer (sinew view) is not built: GLFW (Debian: libglfw3-dev) and "
                    "Dear ImGui (Debian: libimgui-dev) were not both found; scripts/install-dependencies.sh "
                    "installs them (-DSINEW_WITH_VIEWER=OFF silences this)")
  endif()
endif()
# Mesh formats: Assimp reads surface meshes (OBJ, OFF, STL, PLY); zlib inflates compressed .vtu.
find_package(assimp CONFIG REQUIRED)
# Expressions of x, y, z for per-element material parameters (Debian: libmuparser-dev).
find_package(muparser CONFIG REQUIRED)
find_package(ZLIB REQUIRED)
# The tetrahedral mesher is optional because TetGen is AGPL-3.0-or-later: a build with it is a
# combined work under the AGPL (README, "Tetrahedralizing surfaces"). OFF leaves it out.
option(SINEW_WITH_TETGEN "Tetrahedralize surface meshes with TetGen (AGPL-3.0; Debian: libtet1.5-dev)" ON)
set(SINEW_TETGEN_FOUND OFF)
if(SINEW_WITH_TETGEN)
  find_package(TetGen)
  if(TetGen_FOUND)
    set(SINEW_TETGEN_FOUND ON)
  else()
    message(WARNING "Sinew: TetGen (Debian: libtet1.5-dev) not found; surface meshes cannot be "
                    "tetrahedralized (-DSINEW_WITH_TETGEN=OFF silences this)")
  endif()
endif()
# Distributed solves under MPI (src/sinew/distributed/, docs/distributed.md): PETSc with OpenMPI
# (Debian: petsc-dev openmpi-bin). AUTO builds them when PETSc is found; ON requires it.
set(SINEW_WITH_PETSC AUTO CACHE STRING "Distributed Newton solves on PETSc and MPI: AUTO, ON or OFF")
set_property(CACHE SINEW_WITH_PETSC PROPERTY STRINGS AUTO ON OFF)
set(SINEW_PETSC_FOUND OFF)
if(NOT SINEW_WITH_PETSC STREQUAL "OFF" AND "simulation" IN_LIST SINEW_MODULES)
  find_package(PETSc)
  if(PETSc_FOUND)
    set(SINEW_PETSC_FOUND ON)
    message(STATUS "Sinew: distributed solves (mpirun -n N sinew run) with PETSc ${PETSC_VERSION}")
    # METIS, the element partitioner "metis" of the distributed path (Debian's PETSc has
    # PT-Scotch but neither METIS nor ParMETIS); optional, the others work without it.
    find_package(METIS)
    if(METIS_FOUND)
      message(STATUS "Sinew: the distributed path can partition with METIS")
    else()
      message(STATUS "Sinew: METIS not found (Debian: libmetis-dev); the partitioner \"metis\" is not built")
    endif()
  elseif(SINEW_WITH_PETSC STREQUAL "ON")
    message(FATAL_ERROR "Sinew: SINEW_WITH_PETSC=ON but PETSc (petsc.pc) or MPI was not found; "
                        "Debian: apt-get install petsc-dev openmpi-bin")
  else()
    message(STATUS "Sinew: PETSc not found (Debian: petsc-dev); distributed solves are not built")
  endif()
endif()
