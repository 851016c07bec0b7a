file(GLOB SINEW_APP_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
add_executable(sinew_cli ${SINEW_APP_SOURCES})
set_target_properties(sinew_cli PROPERTIES OUTPUT_NAME sinew)
target_link_libraries(sinew_cli PRIVATE sinew::sinew CLI11::CLI11 sinew_warnings)
# `sinew plot` runs app/plot_stats.py with /usr/bin/python3; the script is compiled into the
# program (plot_script.hpp), so an installed sinew needs no data files beside it.
file(READ "${CMAKE_CURRENT_SOURCE_DIR}/plot_stats.py" SINEW_PLOT_SCRIPT)
configure_file(plot_script.hpp.in "${CMAKE_CURRENT_BINARY_DIR}/plot_script.hpp" @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS plot_stats.py)
target_include_directories(sinew_cli PRIVATE "${CMAKE_CURRENT_BINARY_DIR}")
# `sinew view` (app/viewer/), when GLFW and Dear ImGui were found (cmake/SinewDependencies.cmake).
if(SINEW_VIEWER_FOUND)
  file(GLOB SINEW_VIEWER_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/viewer/*.cpp")
  target_sources(sinew_cli PRIVATE ${SINEW_VIEWER_SOURCES})
  target_link_libraries(sinew_cli PRIVATE glfw ImGui::ImGui)
  target_compile_definitions(sinew_cli PRIVATE SINEW_HAVE_VIEWER=1)
endif()
# `sinew run` under mpirun (docs/distributed.md), when PETSc was found.
if(TARGET sinew_distributed)
  target_link_libraries(sinew_cli PRIVATE sinew_distributed)
  set_property(SOURCE commands.cpp ensemble_launch.cpp APPEND PROPERTY COMPILE_DEFINITIONS SINEW_HAVE_PETSC=1)
endif()
install(TARGETS sinew_cli RUNTIME DESTINATION bin)
