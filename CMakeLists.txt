cmake_minimum_required(VERSION 3.25)
project(granflow VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(GRANFLOW_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(GRANFLOW_BUILD_TESTS "Build the GoogleTest suite" ON)
option(GRANFLOW_BUILD_BENCH "Build the Google Benchmark suite" ON)
# For this machine's CPU only (AVX2, FMA and AVX-512 here): ~17 % more grain-steps/s in
# `granflow bench` when measured, before the pair loop had its own AVX2/AVX-512 clones
# (docs/performance.md). Off by default: the binary would not run on an older CPU.
# Results stay bit-identical to a default build: FMA contraction is off in every build.
option(GRANFLOW_NATIVE "Compile for the building machine's CPU (-march=native)" OFF)

# Every dependency is a Debian package (README: "Dependencies").
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(OpenMP REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json REQUIRED)

set(GRANFLOW_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion -Wnon-virtual-dtor
    -Wold-style-cast -Woverloaded-virtual)

add_library(granflow_warnings INTERFACE)
target_compile_options(granflow_warnings INTERFACE ${GRANFLOW_WARNINGS})
# Floating point, for every target: no errno from sqrt and no trapping (granflow reads
# neither; both let the batched contact loop, solver/soft_sphere/pair_batch.cpp, vectorise),
# and no FMA contraction, so a vector lane rounds exactly as the scalar code, with or
# without GRANFLOW_NATIVE. None of these changes a rounding. Never -ffast-math: the
# blow-up probe (integrator.cpp) needs x * 0.0 to stay NaN for non-finite x.
target_compile_options(granflow_warnings INTERFACE -fno-math-errno -fno-trapping-math -ffp-contract=off)
if(GRANFLOW_NATIVE)
  target_compile_options(granflow_warnings INTERFACE -march=native)
endif()
if(GRANFLOW_SANITIZE)
  target_compile_options(granflow_warnings INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer)
  target_link_options(granflow_warnings INTERFACE -fsanitize=address,undefined)
endif()

file(GLOB_RECURSE GRANFLOW_SOURCES CONFIGURE_DEPENDS src/granflow/*.cpp)
add_library(granflow_lib STATIC ${GRANFLOW_SOURCES})
target_include_directories(granflow_lib PUBLIC src)
target_link_libraries(granflow_lib PUBLIC fmt::fmt tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX
                      granflow_warnings)

file(GLOB GRANFLOW_APP_SOURCES CONFIGURE_DEPENDS apps/granflow/*.cpp)
add_executable(granflow ${GRANFLOW_APP_SOURCES})
target_link_libraries(granflow PRIVATE granflow_lib CLI11::CLI11)
# `granflow plot` runs scripts/plot/plot_results.py from this source tree.
target_compile_definitions(granflow PRIVATE GRANFLOW_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

if(GRANFLOW_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(GRANFLOW_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# The default example is compiled into the executable so `granflow run` works anywhere.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/examples/chute_default.toml GRANFLOW_DEFAULT_EXAMPLE)
configure_file(apps/granflow/default_example.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/default_example.cpp @ONLY)
target_sources(granflow PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated/default_example.cpp)
target_include_directories(granflow PRIVATE apps/granflow)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS examples/chute_default.toml)
