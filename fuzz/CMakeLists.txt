# libFuzzer targets (fuzz/README.md). The library is compiled with
# -fsanitize=fuzzer-no-link,address,undefined by the SINEW_BUILD_FUZZERS block of the top-level
# CMakeLists.txt; the targets link with -fsanitize=fuzzer.
set(SINEW_FUZZ_TARGETS fuzz_read_medit fuzz_read_gmsh fuzz_read_tetgen fuzz_read_vtk fuzz_read_vtu
    fuzz_read_surface)
if("scene" IN_LIST SINEW_MODULES)
  list(APPEND SINEW_FUZZ_TARGETS fuzz_scene)
endif()
foreach(target IN LISTS SINEW_FUZZ_TARGETS)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE sinew::sinew)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  set_target_properties(${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/fuzz")
endforeach()
