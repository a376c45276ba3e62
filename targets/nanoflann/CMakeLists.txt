# The nanoflann target (targets/nanoflann/README.md): the library's header comes from Debian's
# libnanoflann-dev (scripts/install-deps.sh) and is copied with its licence into upstream/ at
# configure time, so that kfgi indexes and mutates a copy, never the installed file.
find_file(KFGI_NANOFLANN_HEADER nanoflann.hpp PATHS /usr/include NO_DEFAULT_PATH)
if(NOT KFGI_NANOFLANN_HEADER)
  message(FATAL_ERROR "targets/nanoflann: /usr/include/nanoflann.hpp not found (package libnanoflann-dev; run scripts/install-deps.sh as root)")
endif()
configure_file(${KFGI_NANOFLANN_HEADER} ${CMAKE_CURRENT_SOURCE_DIR}/upstream/nanoflann.hpp COPYONLY)
if(EXISTS /usr/share/doc/libnanoflann-dev/copyright)
  configure_file(/usr/share/doc/libnanoflann-dev/copyright ${CMAKE_CURRENT_SOURCE_DIR}/upstream/LICENSE COPYONLY)
endif()

# The runner is prebuilt: a variant recompiles only knn_search.cpp (with its copy of the header).
add_library(kfgi_knn_main STATIC knn_main.cpp)
add_executable(knn knn_search.cpp)
target_include_directories(knn PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/upstream)
target_link_libraries(knn PRIVATE kfgi_knn_main)
