# Benchmark programs (run by bench/*.sh, not by ctest).
add_executable(kfgi-edit-sampler edit_sampler.cpp)
target_link_libraries(kfgi-edit-sampler PRIVATE kfgi_db kfgi_patch)
add_executable(kfgi-patch-bench patch_apply.cpp)
target_link_libraries(kfgi-patch-bench PRIVATE kfgi_patch kfgi_db)
