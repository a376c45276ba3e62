# Thin command-line front ends over lib/.
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
add_executable(kf-index kf_index.cpp)
target_link_libraries(kf-index PRIVATE kfgi_index kfgi_db kfgi_config CLI11::CLI11 nlohmann_json::nlohmann_json)
