# Thin command-line front ends over lib/.
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
add_executable(kf-index kf_index.cpp)
target_link_libraries(kf-index PRIVATE kfgi_index kfgi_db kfgi_config CLI11::CLI11 nlohmann_json::nlohmann_json)
add_executable(kf-patch kf_patch.cpp)
target_link_libraries(kf-patch PRIVATE kfgi_patch kfgi_db kfgi_config CLI11::CLI11)
add_executable(kf-eval kf_eval.cpp)
target_link_libraries(kf-eval PRIVATE kfgi_eval kfgi_patch kfgi_db kfgi_config CLI11::CLI11 nlohmann_json::nlohmann_json)
