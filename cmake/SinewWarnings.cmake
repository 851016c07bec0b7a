# Warnings as an interface target: every Sinew target links sinew_warnings.
add_library(sinew_warnings INTERFACE)
target_compile_options(sinew_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wcast-align -Woverloaded-virtual
  -Wimplicit-fallthrough -Wno-maybe-uninitialized)
if(SINEW_WARNINGS_AS_ERRORS)
  target_compile_options(sinew_warnings INTERFACE -Werror)
endif()
if(SINEW_SANITIZE)
  target_compile_options(sinew_warnings INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                                                  -fno-sanitize-recover=undefined)
  target_link_options(sinew_warnings INTERFACE -fsanitize=address,undefined)
endif()
