# The verification studies: a small library the test suite runs quickly, and the sinew_verify
# tool behind the report (verification/run.sh → docs/verification.md).
add_library(sinew_verification STATIC studies.cpp)
target_include_directories(sinew_verification PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(sinew_verification PUBLIC sinew::sinew PRIVATE sinew_warnings)

add_executable(sinew_verify main.cpp)
target_link_libraries(sinew_verify PRIVATE sinew_verification sinew_warnings)
