# FindPETSc: PETSc through its pkg-config file (petsc.pc), and the MPI it was built with.
# Debian (petsc-dev) installs petsc.pc under /usr/lib/petscdir/<version>/<arch>/lib/pkgconfig,
# with an alternatives link in the multiarch pkgconfig folder; both are searched.
# Defines the imported target PETSc::PETSc (PETSc and MPI).
find_package(PkgConfig QUIET)
set(PETSc_FOUND FALSE)
if(PKG_CONFIG_FOUND)
  file(GLOB _sinew_petsc_pc_dirs "/usr/lib/petscdir/*/*/lib/pkgconfig")
  set(_sinew_saved_pkg_config_path "$ENV{PKG_CONFIG_PATH}")
  string(REPLACE ";" ":" _sinew_petsc_pc_path "${_sinew_petsc_pc_dirs}")
  set(ENV{PKG_CONFIG_PATH} "$ENV{PKG_CONFIG_PATH}:${_sinew_petsc_pc_path}")
  pkg_check_modules(PETSC QUIET IMPORTED_TARGET petsc)
  set(ENV{PKG_CONFIG_PATH} "${_sinew_saved_pkg_config_path}")
  if(PETSC_FOUND)
    # The C interface through the C++ compiler (the project enables no C); no MPI C++ bindings.
    set(MPI_CXX_SKIP_MPICXX ON)
    find_package(MPI QUIET COMPONENTS CXX)
  endif()
endif()

include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(PETSc REQUIRED_VARS PETSC_LINK_LIBRARIES MPI_CXX_FOUND
                                  VERSION_VAR PETSC_VERSION)

if(PETSc_FOUND AND NOT TARGET PETSc::PETSc)
  add_library(PETSc::PETSc INTERFACE IMPORTED)
  target_link_libraries(PETSc::PETSc INTERFACE PkgConfig::PETSC MPI::MPI_CXX)
endif()
