function(kfgi_unit_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE GTest::gtest_main)
  gtest_discover_tests(${name} PROPERTIES LABELS unit
                       WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} DISCOVERY_TIMEOUT 30)
endfunction()

# (The target's own tests, test_ate, test_synth and test_kernels, are in target-kfusion/test.)
find_package(SQLite3 REQUIRED)
# One test file per module: core, config, eval, db, patch (edit rules and patches), index, search,
# confirm, report, stats.
foreach(t test_index test_edit_rules test_db)
  kfgi_unit_test(${t} ${t}.cpp)
  target_link_libraries(${t} PRIVATE kfgi_index kfgi_patch kfgi_db SQLite::SQLite3)
  target_compile_definitions(${t} PRIVATE KFGI_SRC="${CMAKE_SOURCE_DIR}")
endforeach()

kfgi_unit_test(test_core test_core.cpp)
target_link_libraries(test_core PRIVATE kfgi_core)

kfgi_unit_test(test_config test_config.cpp)
target_link_libraries(test_config PRIVATE kfgi_config)

kfgi_unit_test(test_eval test_eval.cpp)
target_link_libraries(test_eval PRIVATE kfgi_eval)

kfgi_unit_test(test_confirm test_confirm.cpp)
target_link_libraries(test_confirm PRIVATE kfgi_confirm)

kfgi_unit_test(test_patch test_patch.cpp)
target_link_libraries(test_patch PRIVATE kfgi_patch kfgi_index kfgi_db)
target_compile_definitions(test_patch PRIVATE KFGI_SRC="${CMAKE_SOURCE_DIR}")

kfgi_unit_test(test_search test_search.cpp)
target_link_libraries(test_search PRIVATE kfgi_search)

kfgi_unit_test(test_stats test_stats.cpp)
target_link_libraries(test_stats PRIVATE kfgi_stats)

kfgi_unit_test(test_report test_report.cpp)
target_link_libraries(test_report PRIVATE kfgi_report)
add_custom_target(unit-tests DEPENDS test_ate test_synth test_kernels test_index test_edit_rules test_db
                  test_config test_eval test_confirm test_patch test_search test_stats test_report)
