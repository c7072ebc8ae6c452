# stickbot: human motion -> robot motion. One project, four libraries, one CLI.
#   nn    (depends on nothing of ours)
#   data  (depends on nothing of ours)
#   train (nn, data)
#   infer (nn, data, train)
cmake_minimum_required(VERSION 3.25)
project(stickbot VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(STICKBOT_NATIVE "Compile for this machine's CPU (-march=native)" ON)
option(STICKBOT_SANITIZE "Build with AddressSanitizer + UBSan" OFF)
option(STICKBOT_BLAS "Route nn GEMMs to OpenBLAS (cblas) when found" ON)
option(STICKBOT_TESTS "Build the tests" ON)
option(STICKBOT_BENCH "Build the Google Benchmark programs" ON)

set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O3 -g -DNDEBUG")
if(STICKBOT_NATIVE)
  add_compile_options(-march=native)
endif()
# GCC 12 reports false maybe-uninitialized warnings inside its own AVX-512 intrinsics headers.
add_compile_options(-Wall -Wextra -Wno-unused-parameter -Wno-maybe-uninitialized)
if(STICKBOT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

include(cmake/dependencies.cmake)

# Everything includes from the repository root: #include "nn/linear.h".
add_subdirectory(nn)
add_subdirectory(data)
add_subdirectory(train)
add_subdirectory(infer)
add_subdirectory(cli)

if(STICKBOT_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(STICKBOT_BENCH)
  add_subdirectory(bench)
endif()
