# Warnings as an interface target: every Sinew target links sinew_warnings.
add_library(sinew_warnings INTERFACE)
target_compile_options(sinew_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wcast-align -Woverloaded-virtual
  -Wimplicit-fallthrough)
# GCC 12 reports -Wrestrict false positives inside libstdc++'s std::string (GCC bug 105329) and
# -Wmaybe-uninitialized ones inside Eigen; clang (the fuzzers) knows neither option.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(sinew_warnings INTERFACE -Wno-restrict -Wno-maybe-uninitialized)
endif()
if(SINEW_WARNINGS_AS_ERRORS)
  target_compile_options(sinew_warnings INTERFACE -Werror)
endif()
if(SINEW_SANITIZE)
  target_compile_options(sinew_warnings INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                                                  -fno-sanitize-recover=undefined)
  target_link_options(sinew_warnings INTERFACE -fsanitize=address,undefined)
endif()
