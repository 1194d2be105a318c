# libFuzzer harnesses for every reader of untrusted bytes (radar PNG, LiDAR .bin, CSV tables and
# the ego-motion readers, text extrinsics, JSON guesses, the landscape and task resume checkpoints, and the
# described layouts' images, LiDAR text / PCD, stamp files and YAML), built
# with clang (libFuzzer is clang's) from the reader sources directly, and each run for a
# bounded time as a test from its checked-in seed corpus.
find_program(LIRACO_CLANGXX NAMES clang++-14 clang++)
if(NOT LIRACO_FUZZ OR NOT LIRACO_CLANGXX)
  message(STATUS "liraco: fuzz tests disabled (no clang++ or LIRACO_FUZZ=OFF)")
  return()
endif()
set(LIRACO_FUZZ_SECONDS 25 CACHE STRING "Seconds each fuzz harness runs in the tests (longer campaigns: -DLIRACO_FUZZ_SECONDS=600)")
set(src ${PROJECT_SOURCE_DIR}/src)
set(common_sources ${src}/util/input_error.cpp ${src}/io/file_bytes.cpp ${src}/io/pending_output.cpp
    ${src}/util/checked_number.cpp)
set(extrinsic_sources ${src}/io/calib_files.cpp ${src}/io/extrinsic_file.cpp ${src}/geometry/extrinsic.cpp
    ${src}/geometry/rotation.cpp ${src}/io/yaml_guard.cpp)
set(fuzz_radar_png_sources ${src}/io/radar_png.cpp ${src}/io/gray_image.cpp ${src}/data/radar_sweep.cpp ${src}/geometry/rotation.cpp)
set(fuzz_layout_inputs_sources ${src}/io/gray_image.cpp ${src}/io/bare_polar_image.cpp ${src}/data/radar_sweep.cpp
    ${src}/io/lidar_text.cpp ${src}/io/lidar_pcd.cpp ${src}/data/lidar_scan.cpp ${src}/io/stamp_files.cpp
    ${src}/io/layout_description.cpp ${src}/lidar/spin_times.cpp ${extrinsic_sources})
set(fuzz_lidar_bin_sources ${src}/io/lidar_bin.cpp ${src}/data/lidar_scan.cpp)
set(fuzz_csv_ego_motion_sources ${src}/io/csv_table.cpp ${src}/io/ego_motion_files.cpp ${src}/motion/planar_motion.cpp
    ${src}/geometry/rotation.cpp)
set(fuzz_extrinsic_sources ${extrinsic_sources})
set(fuzz_json_guess_sources ${extrinsic_sources})
set(fuzz_landscape_checkpoint_sources ${src}/io/landscape_checkpoint.cpp ${src}/io/checkpoint_file.cpp)
set(fuzz_task_checkpoint_sources ${src}/io/task_checkpoint.cpp ${src}/io/checkpoint_file.cpp)
foreach(target radar_png lidar_bin csv_ego_motion extrinsic json_guess landscape_checkpoint task_checkpoint layout_inputs)
  set(binary ${CMAKE_CURRENT_BINARY_DIR}/fuzz_${target})
  set(sources ${fuzz_${target}_sources} ${common_sources})
  list(REMOVE_DUPLICATES sources)
  add_custom_command(OUTPUT ${binary}
    COMMAND ${LIRACO_CLANGXX} -std=c++20 -O1 -g -fsanitize=fuzzer,address,undefined
            -I${PROJECT_SOURCE_DIR}/include -isystem /usr/include/eigen3
            ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${target}.cpp ${sources} -lpng -ljpeg -lyaml-cpp -o ${binary}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${target}.cpp ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_checks.hpp ${sources}
    COMMENT "Building libFuzzer harness fuzz_${target}")
  add_custom_target(fuzz_${target} ALL DEPENDS ${binary})
  # New inputs go to the first corpus folder, in the build tree; the seeds stay untouched.
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/corpus_${target})
  add_test(NAME fuzz_${target}
           COMMAND ${binary} -max_total_time=${LIRACO_FUZZ_SECONDS} -seed=1 -rss_limit_mb=2048
                   -timeout=10 ${CMAKE_CURRENT_BINARY_DIR}/corpus_${target} ${CMAKE_CURRENT_SOURCE_DIR}/corpus_${target})
endforeach()
