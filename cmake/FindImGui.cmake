# FindImGui: Dear ImGui as shipped by Debian 12 (libimgui-dev: headers in include/imgui, its
# GLFW and OpenGL 3 backends compiled into the static libimgui.a, which takes stb's rectangle
# packer and font rasterizer from libstb). Defines the imported target ImGui::ImGui; include
# <imgui.h> and <backends/imgui_impl_glfw.h>.
find_path(IMGUI_INCLUDE_DIR imgui.h PATH_SUFFIXES imgui)
find_path(IMGUI_BACKENDS_DIR backends/imgui_impl_opengl3.h PATHS "${IMGUI_INCLUDE_DIR}" NO_DEFAULT_PATH)
find_library(IMGUI_LIBRARY imgui)
find_library(IMGUI_STB_LIBRARY stb)

include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(ImGui
  REQUIRED_VARS IMGUI_LIBRARY IMGUI_STB_LIBRARY IMGUI_INCLUDE_DIR IMGUI_BACKENDS_DIR)

if(ImGui_FOUND AND NOT TARGET ImGui::ImGui)
  add_library(ImGui::ImGui UNKNOWN IMPORTED)
  set_target_properties(ImGui::ImGui PROPERTIES
    IMPORTED_LOCATION "${IMGUI_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${IMGUI_INCLUDE_DIR}"
    INTERFACE_LINK_LIBRARIES "${IMGUI_STB_LIBRARY};${CMAKE_DL_LIBS}")
endif()
mark_as_advanced(IMGUI_INCLUDE_DIR IMGUI_BACKENDS_DIR IMGUI_LIBRARY IMGUI_STB_LIBRARY)
