# The target's own unit tests (GoogleTest, label "unit", run by make test and under the
# sanitizers); like the target, they know nothing of the engine.
function(kfusion_unit_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE GTest::gtest_main)
  gtest_discover_tests(${name} PROPERTIES LABELS unit
                       WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} DISCOVERY_TIMEOUT 30)
endfunction()
get_filename_component(KFUSION_DATA ${CMAKE_CURRENT_SOURCE_DIR}/../data ABSOLUTE)

kfusion_unit_test(test_ate test_ate.cpp)
target_link_libraries(test_ate PRIVATE kfusion_ate)

kfusion_unit_test(test_synth test_synth.cpp)
target_link_libraries(test_synth PRIVATE kfusion_synth)
target_compile_definitions(test_synth PRIVATE KFUSION_DATA_DIR="${KFUSION_DATA}")

kfusion_unit_test(test_kernels test_kernels.cpp)
target_link_libraries(test_kernels PRIVATE kfusion_core kfusion_kernels kfusion_synth)
target_compile_definitions(test_kernels PRIVATE KFUSION_DATA_DIR="${KFUSION_DATA}")
