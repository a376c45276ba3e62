# The tiny second target: its runner as a prebuilt library (a variant relinks only tiny.cpp).
add_library(kfgi_tiny_main STATIC tiny_main.cpp)
add_executable(tiny-bench tiny.cpp)
target_link_libraries(tiny-bench PRIVATE kfgi_tiny_main)
