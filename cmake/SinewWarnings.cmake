# Warnings as an interface target: every Sinew target links sinew_warnings.
add_library(sinew_warnings INTERFACE)
target_compile_options(sinew_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wcast-align -Woverloaded-virtual
  -Wimplicit-fallthrough)
# GCC 12 reports -Wrestrict and -Wstringop-overflow false positives inside libstdc++'s
# std::string at -O3 (GCC bugs 105329 and 105651: a copy of a string it cannot prove short;
# the tests' precompiled headers bring out the second) and -Wmaybe-uninitialized ones inside
# Eigen; clang (the fuzzers) knows none of these options.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(sinew_warnings INTERFACE -Wno-restrict -Wno-stringop-overflow -Wno-maybe-uninitialized)
endif()
if(SINEW_WARNINGS_AS_ERRORS)
  target_compile_options(sinew_warnings INTERFACE -Werror)
endif()
if(SINEW_SANITIZE)
  target_compile_options(sinew_warnings INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                                                  -fno-sanitize-recover=undefined)
  target_link_options(sinew_warnings INTERFACE -fsanitize=address,undefined)
endif()
