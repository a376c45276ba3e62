# target-kfusion: our own sequential KinectFusion, its benchmark and its synthetic sequences.
# A program of its own: nothing here includes or links anything from lib/.
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(CLI11 REQUIRED)

# Trajectories and ATE (not mutated, may use Eigen).
add_library(kfusion_ate STATIC src/ate.cpp)
target_include_directories(kfusion_ate PUBLIC include)
target_link_libraries(kfusion_ate PRIVATE Eigen3::Eigen)

add_executable(kfusion-ate src/kfusion_ate_main.cpp)
target_link_libraries(kfusion-ate PRIVATE kfusion_ate CLI11::CLI11)

find_package(nlohmann_json REQUIRED)

# OpenCV's core, imgproc and imgcodecs: Debian 12's split -dev packages (scripts/install-deps.sh)
# ship no CMake config and no .pc file, so the headers and the three libraries are found here.
find_path(KFUSION_OPENCV_INCLUDE opencv2/imgcodecs.hpp PATH_SUFFIXES opencv4 REQUIRED)
add_library(kfusion_opencv INTERFACE)
target_include_directories(kfusion_opencv SYSTEM INTERFACE ${KFUSION_OPENCV_INCLUDE})
foreach(part imgcodecs imgproc core)
  find_library(KFUSION_OPENCV_${part} opencv_${part} REQUIRED)
  target_link_libraries(kfusion_opencv INTERFACE ${KFUSION_OPENCV_${part}})
endforeach()

# Image formats of the benchmark world (PNG via OpenCV's imgcodecs, SLAMBench .raw).
add_library(kfusion_io STATIC src/image_io.cpp)
target_include_directories(kfusion_io PUBLIC include)
target_link_libraries(kfusion_io PRIVATE kfusion_opencv INTERFACE kfusion_opencv)

# The analytic scene: what kfusion-synth renders and the true surface the map is measured against.
add_library(kfusion_scene STATIC src/scene.cpp)
target_include_directories(kfusion_scene PUBLIC include)
target_link_libraries(kfusion_scene PRIVATE nlohmann_json::nlohmann_json)

# The synthetic living room: trajectories, camera, noise.
add_library(kfusion_synth STATIC src/synth.cpp)
target_include_directories(kfusion_synth PUBLIC include)
target_link_libraries(kfusion_synth PUBLIC kfusion_scene kfusion_io kfusion_ate PRIVATE nlohmann_json::nlohmann_json)

add_executable(kfusion-synth src/kfusion_synth_main.cpp)
target_link_libraries(kfusion-synth PRIVATE kfusion_synth CLI11::CLI11)
target_compile_definitions(kfusion-synth PRIVATE KFUSION_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")

# The names these two tools had until 2026-12-18 (kf-synth, kf-ate), kept for one release as
# links beside them, so that older commands (results/ READMEs) still run.
foreach(tool synth ate)
  add_custom_command(TARGET kfusion-${tool} POST_BUILD
    COMMAND ${CMAKE_COMMAND} -E create_symlink kfusion-${tool} $<TARGET_FILE_DIR:kfusion-${tool}>/kf-${tool})
endforeach()

find_package(yaml-cpp REQUIRED)

# The mutated translation unit alone, so a variant rebuilds only this object.
# The 6x6 solve and the exponential map, which the kernels call but kfgi does not mutate.
add_library(kfusion_solve STATIC src/solve.cpp)
target_include_directories(kfusion_solve PUBLIC include)
add_library(kfusion_kernels STATIC src/kernels.cpp)
target_include_directories(kfusion_kernels PUBLIC include)
target_link_libraries(kfusion_kernels PUBLIC kfusion_solve)

# Everything else of the target that kfgi does not mutate (link it before the kernels).
add_library(kfusion_core STATIC src/pipeline.cpp src/sequence.cpp src/reconstruction.cpp)
target_include_directories(kfusion_core PUBLIC include)
target_link_libraries(kfusion_core PUBLIC kfusion_scene kfusion_io kfusion_ate PRIVATE yaml-cpp)

# The runner as a library, so that a variant is the mutated kernels object linked with the
# prebuilt rest (see build.link in configs/kfusion.yaml).
add_library(kfusion_bench_main STATIC src/kfusion_bench_main.cpp)
target_link_libraries(kfusion_bench_main PUBLIC kfusion_core PRIVATE CLI11::CLI11 nlohmann_json::nlohmann_json)
add_executable(kfusion-bench src/kernels.cpp)
target_include_directories(kfusion-bench PRIVATE include)
target_link_libraries(kfusion-bench PRIVATE kfusion_bench_main kfusion_core kfusion_solve)

# Its unit tests, beside it.
add_subdirectory(test)
