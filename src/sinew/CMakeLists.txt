# One library; each folder is a module and a namespace (sinew::<module>). The dependency order
# (docs/architecture.md) is checked by tests/architecture/check_dependencies.py.
set(SINEW_SOURCES)
foreach(module IN LISTS SINEW_MODULES)
  file(GLOB_RECURSE module_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${module}/*.cpp")
  list(APPEND SINEW_SOURCES ${module_sources})
endforeach()

add_library(sinew ${SINEW_SOURCES})
add_library(sinew::sinew ALIAS sinew)
target_include_directories(sinew PUBLIC "${PROJECT_SOURCE_DIR}/src")
target_link_libraries(sinew
  PUBLIC Eigen3::Eigen fmt::fmt nlohmann_json::nlohmann_json TBB::tbb
  PRIVATE CHOLMOD::CHOLMOD ${CMAKE_DL_LIBS} sinew_warnings)
target_compile_definitions(sinew PUBLIC SINEW_VERSION="${PROJECT_VERSION}")
set_target_properties(sinew PROPERTIES POSITION_INDEPENDENT_CODE ON)
# Mesh formats (see cmake/SinewDependencies.cmake).
target_link_libraries(sinew PRIVATE assimp::assimp ZLIB::ZLIB)
# Spatial expressions of per-element material fields (scene/spatial_expression.hpp).
target_link_libraries(sinew PRIVATE muparser::muparser)
if("render" IN_LIST SINEW_MODULES)
  target_link_libraries(sinew PRIVATE OpenGL::OpenGL OpenGL::EGL PNG::PNG)
endif()
if(SINEW_TETGEN_FOUND)
  target_link_libraries(sinew PRIVATE TetGen::TetGen)
  target_compile_definitions(sinew PRIVATE SINEW_HAVE_TETGEN=1)
endif()
# The distributed module (optional, cmake/SinewDependencies.cmake) is a library of its own, so
# only its sources see PETSc's and MPI's headers and flags.
if(SINEW_PETSC_FOUND)
  file(GLOB SINEW_DISTRIBUTED_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/distributed/*.cpp")
  add_library(sinew_distributed STATIC ${SINEW_DISTRIBUTED_SOURCES})
  add_library(sinew::distributed ALIAS sinew_distributed)
  target_link_libraries(sinew_distributed PUBLIC sinew PRIVATE PETSc::PETSc sinew_warnings)
  set_target_properties(sinew_distributed PROPERTIES POSITION_INDEPENDENT_CODE ON)
  if(METIS_FOUND)
    target_link_libraries(sinew_distributed PRIVATE METIS::METIS)
    target_compile_definitions(sinew_distributed PRIVATE SINEW_HAVE_METIS=1)
  endif()
endif()
