find_package(GTest REQUIRED)
include(GoogleTest)
# gransph_add_test(<name> <sources...>): one GoogleTest binary linked to the engine, registered with CTest.
# Sources that include device kernels are compiled by nvcc in the CUDA backend.
function(gransph_add_test name)
  add_executable(${name} ${ARGN})
  gransph_backend_sources(${ARGN})
  target_link_libraries(${name} PRIVATE gransph::engine GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)  # helpers shared by tests
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120 PROPERTIES LABELS ${name})
endfunction()
