# Each e2e test is a bash script run with the build's bin/ folder and the source root.
function(kfgi_e2e_test name)
  add_test(NAME e2e.${name}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/${name}.sh
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(e2e.${name} PROPERTIES LABELS e2e
    ENVIRONMENT "KFGI_BIN=${CMAKE_BINARY_DIR}/bin;KFGI_SRC=${CMAKE_SOURCE_DIR};KFGI_TMP=${CMAKE_CURRENT_BINARY_DIR}/tmp-${name}")
endfunction()

kfgi_e2e_test(kf_ate)
kfgi_e2e_test(kf_synth)
kfgi_e2e_test(kfusion_bench)
kfgi_e2e_test(kf_index)
kfgi_e2e_test(index_deletions)
kfgi_e2e_test(kf_patch)
kfgi_e2e_test(kf_eval_tiny)
kfgi_e2e_test(kf_eval_kfusion)
kfgi_e2e_test(kf_search_tiny)
kfgi_e2e_test(kf_patch_results)
kfgi_e2e_test(kf_report_kfusion)
kfgi_e2e_test(reliability_tiny)
kfgi_e2e_test(bad_input)
kfgi_e2e_test(cost_counts_tiny)
kfgi_e2e_test(cache_keys_tiny)
kfgi_e2e_test(safety_flags)
kfgi_e2e_test(mutated_measures_nothing)
kfgi_e2e_test(header_edits_tiny)
kfgi_e2e_test(kf_init_tiny)
kfgi_e2e_test(plain_target)
