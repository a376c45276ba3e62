function(kfgi_unit_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE GTest::gtest_main)
  gtest_discover_tests(${name} PROPERTIES LABELS unit
                       WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} DISCOVERY_TIMEOUT 30)
endfunction()

# (The target's own tests, test_ate, test_synth and test_kernels, are in target-kfusion/test.)
find_package(SQLite3 REQUIRED)
kfgi_unit_test(test_index test_index.cpp)
target_link_libraries(test_index PRIVATE kfgi_index kfgi_patch kfgi_db SQLite::SQLite3)
target_compile_definitions(test_index PRIVATE KFGI_SRC="${CMAKE_SOURCE_DIR}")

kfgi_unit_test(test_patch test_patch.cpp)
target_link_libraries(test_patch PRIVATE kfgi_patch kfgi_index kfgi_db)
target_compile_definitions(test_patch PRIVATE KFGI_SRC="${CMAKE_SOURCE_DIR}")

kfgi_unit_test(test_search test_search.cpp)
target_link_libraries(test_search PRIVATE kfgi_search)

kfgi_unit_test(test_stats test_stats.cpp)
target_link_libraries(test_stats PRIVATE kfgi_stats)

kfgi_unit_test(test_report test_report.cpp)
target_link_libraries(test_report PRIVATE kfgi_report)
add_custom_target(unit-tests DEPENDS test_ate test_synth test_kernels test_index test_patch test_search test_stats test_report)
