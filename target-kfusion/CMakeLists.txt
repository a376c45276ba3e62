# target-kfusion: our own sequential KinectFusion, its benchmark and its synthetic sequences.
# A program of its own: nothing here includes or links anything from lib/.
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(CLI11 REQUIRED)

# Trajectories and ATE (not mutated, may use Eigen).
add_library(kfusion_ate STATIC src/ate.cpp)
target_include_directories(kfusion_ate PUBLIC include)
target_link_libraries(kfusion_ate PRIVATE Eigen3::Eigen)

add_executable(kf-ate src/kf_ate_main.cpp)
target_link_libraries(kf-ate PRIVATE kfusion_ate CLI11::CLI11)
