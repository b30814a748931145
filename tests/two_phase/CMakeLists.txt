# One test file per binary (see tests/verification/CMakeLists.txt).
gransph_add_test(test_static_bed test_static_bed.cpp)
target_include_directories(test_static_bed PRIVATE ${PROJECT_SOURCE_DIR}/problems/static_bed)
gransph_add_test(test_dry_collapse test_dry_collapse.cpp)
target_include_directories(test_dry_collapse PRIVATE ${PROJECT_SOURCE_DIR}/problems/dry_collapse)
gransph_add_test(test_features test_features.cpp)

# Impossible feature combinations fail at compile time with a message naming the problem.
add_test(NAME Features.ImpossibleCombinationFailsToCompile
         COMMAND ${CMAKE_CXX_COMPILER} -std=c++17 -fsyntax-only -I${PROJECT_SOURCE_DIR}/include
                 ${CMAKE_CURRENT_SOURCE_DIR}/features_compile_fail.cpp)
set_tests_properties(Features.ImpossibleCombinationFailsToCompile PROPERTIES
                     PASS_REGULAR_EXPRESSION "dilatancy \\(frictional dilatation/contraction\\) needs a granular phase")
gransph_add_test(test_implicit_viscosity test_implicit_viscosity.cpp)
