# LLVM/Clang 19.1 from Debian, pinned to /usr/lib/llvm-19 so that clang-14's config
# (also on the image) is never picked up. Only lib/index links the result.
set(KFGI_LLVM_PREFIX "/usr/lib/llvm-19" CACHE PATH "Prefix of LLVM/Clang 19")
find_package(LLVM 19.1 REQUIRED CONFIG HINTS ${KFGI_LLVM_PREFIX}/lib/cmake/llvm NO_DEFAULT_PATH)
find_package(Clang REQUIRED CONFIG PATHS ${LLVM_LIBRARY_DIR}/cmake/clang NO_DEFAULT_PATH)
message(STATUS "kfgi: LLVM ${LLVM_PACKAGE_VERSION} at ${LLVM_LIBRARY_DIR}")

add_library(kfgi_clang INTERFACE)
target_include_directories(kfgi_clang SYSTEM INTERFACE ${LLVM_INCLUDE_DIRS} ${CLANG_INCLUDE_DIRS})
target_compile_definitions(kfgi_clang INTERFACE ${LLVM_DEFINITIONS_LIST})
target_link_directories(kfgi_clang INTERFACE ${LLVM_LIBRARY_DIR})
target_link_libraries(kfgi_clang INTERFACE clang-cpp LLVM)
# Builtin headers (stddef.h, ...) for the tools we run on user code.
set(KFGI_CLANG_RESOURCE_DIR "${LLVM_LIBRARY_DIR}/clang/${LLVM_VERSION_MAJOR}" CACHE PATH "Clang resource dir")
