# Benchmark programs (run by bench/*.sh, not by ctest).
add_executable(kfgi-edit-sampler edit_sampler.cpp)
target_link_libraries(kfgi-edit-sampler PRIVATE kfgi_db)
