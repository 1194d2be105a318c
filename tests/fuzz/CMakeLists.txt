# libFuzzer harnesses for the radar PNG and LiDAR .bin parsers, built with clang (libFuzzer is
# clang's) from the parser sources directly, and run for a bounded time as tests.
find_program(LIRACO_CLANGXX NAMES clang++-14 clang++)
if(NOT LIRACO_FUZZ OR NOT LIRACO_CLANGXX)
  message(STATUS "liraco: fuzz tests disabled (no clang++ or LIRACO_FUZZ=OFF)")
  return()
endif()
set(LIRACO_FUZZ_SECONDS 20 CACHE STRING "Seconds each fuzz harness runs in the tests")
set(parser_sources
  ${PROJECT_SOURCE_DIR}/src/io/radar_png.cpp ${PROJECT_SOURCE_DIR}/src/io/lidar_bin.cpp
  ${PROJECT_SOURCE_DIR}/src/io/file_bytes.cpp ${PROJECT_SOURCE_DIR}/src/data/radar_sweep.cpp
  ${PROJECT_SOURCE_DIR}/src/data/lidar_scan.cpp)
foreach(target radar_png lidar_bin)
  set(binary ${CMAKE_CURRENT_BINARY_DIR}/fuzz_${target})
  add_custom_command(OUTPUT ${binary}
    COMMAND ${LIRACO_CLANGXX} -std=c++20 -O1 -g -fsanitize=fuzzer,address,undefined
            -I${PROJECT_SOURCE_DIR}/include -isystem /usr/include/eigen3
            ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${target}.cpp ${parser_sources} -lpng -o ${binary}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${target}.cpp ${parser_sources}
    COMMENT "Building libFuzzer harness fuzz_${target}")
  add_custom_target(fuzz_${target} ALL DEPENDS ${binary})
  # New inputs go to the first corpus folder, in the build tree; the seeds stay untouched.
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/corpus_${target})
  add_test(NAME fuzz_${target}
           COMMAND ${binary} -max_total_time=${LIRACO_FUZZ_SECONDS} -seed=1 -rss_limit_mb=2048
                   -timeout=10 ${CMAKE_CURRENT_BINARY_DIR}/corpus_${target} ${CMAKE_CURRENT_SOURCE_DIR}/corpus_${target})
endforeach()
