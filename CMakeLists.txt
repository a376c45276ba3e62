cmake_minimum_required(VERSION 3.25)
project(kfgi VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# SLAMBench builds its C++ kernels with -O3; so do we (the benchmark world must not be a slow strawman).
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")

option(KFGI_WERROR "Treat warnings as errors (CI)" OFF)
# make test SANITIZE=1: everything built with AddressSanitizer and UndefinedBehaviorSanitizer
# (any report fails the test that triggered it).
option(KFGI_SANITIZE "Build with -fsanitize=address,undefined" OFF)
if(KFGI_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -O1)
  add_link_options(-fsanitize=address,undefined)
endif()
# make fuzz: the libFuzzer targets of test/fuzz (clang-19 only).
option(KFGI_FUZZ "Build the libFuzzer targets (CXX must be clang++-19)" OFF)
if(KFGI_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

add_compile_options(-Wall -Wextra)
# (Not in sanitizer or fuzz builds: GCC warns falsely on instrumented code, e.g. -Wnonnull in
# Clang's headers; the plain build is where warnings are errors.)
if(KFGI_WERROR AND NOT KFGI_SANITIZE AND NOT KFGI_FUZZ)
  add_compile_options(-Werror)
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

enable_testing()
find_package(GTest REQUIRED)
include(GoogleTest)
find_package(Threads REQUIRED)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_SOURCE_DIR}/cmake)
include(KfgiClang)   # LLVM/Clang 19.1, pinned to one prefix

# The program being improved: knows nothing of the engine.
add_subdirectory(target-kfusion)
# A second target from a public project (nanoflann, a KD-tree library): knows nothing of the engine.
add_subdirectory(targets/nanoflann)
# The engine and its front ends.
add_subdirectory(lib)
add_subdirectory(tools)
add_subdirectory(test)
add_subdirectory(bench)
