cmake_minimum_required(VERSION 3.25)
project(liraco VERSION 0.1.0 LANGUAGES C CXX)

option(LIRACO_BUILD_TESTS "Build the unit tests" ON)
option(LIRACO_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(LIRACO_FUZZ "Build the libFuzzer harnesses with clang (found automatically)" ON)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED)
find_package(embree 3 REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(NLopt REQUIRED PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/nlopt_cxx NO_DEFAULT_PATH)
find_package(PNG REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)

# Warnings are errors on our own code only; third-party headers come in as SYSTEM.
set(LIRACO_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion -Werror)
# No fused multiply-add contraction: the AVX2 clones and the scalar code must round alike,
# so both indexes (and the numpy reference) see the same numbers. No errno from libm and no
# FP traps: both only let the compiler vectorise and if-convert; no result changes.
add_compile_options(-ffp-contract=off -fno-math-errno -fno-trapping-math)
if(LIRACO_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

file(GLOB_RECURSE LIRACO_LIB_SOURCES CONFIGURE_DEPENDS src/*.cpp)
list(FILTER LIRACO_LIB_SOURCES EXCLUDE REGEX "src/app/.*")
add_library(liraco_core STATIC ${LIRACO_LIB_SOURCES})
target_include_directories(liraco_core PUBLIC include)
target_compile_options(liraco_core PRIVATE ${LIRACO_WARNINGS})
target_compile_definitions(liraco_core PUBLIC LIRACO_VERSION="${PROJECT_VERSION}")
target_link_libraries(liraco_core PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX embree NLopt::nlopt_cxx
  PNG::PNG nlohmann_json::nlohmann_json hdf5::hdf5)

file(GLOB LIRACO_APP_SOURCES CONFIGURE_DEPENDS src/app/*.cpp)
add_executable(liraco ${LIRACO_APP_SOURCES})
target_compile_options(liraco PRIVATE ${LIRACO_WARNINGS})
target_link_libraries(liraco PRIVATE liraco_core CLI11::CLI11)
# The analysis scripts run with Debian's python3 (python3-numpy/h5py/matplotlib); a python3
# earlier on PATH may lack them. Both can be overridden at run time (LIRACO_PYTHON,
# LIRACO_ANALYSIS_DIR).
find_program(LIRACO_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT LIRACO_PYTHON)
  find_program(LIRACO_PYTHON NAMES python3 REQUIRED)
endif()
target_compile_definitions(liraco PRIVATE LIRACO_ANALYSIS_DIR="${PROJECT_SOURCE_DIR}/analysis"
                                          LIRACO_PYTHON_EXE="${LIRACO_PYTHON}")

if(LIRACO_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
