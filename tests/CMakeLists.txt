find_package(GTest REQUIRED)
include(GoogleTest)

set(LIRACO_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "Real sensor data (read-only, optional)")

# ctest -j runs two OpenMP programs on the cores at once; libgomp's default idle spin (300000 polls
# at every barrier) then steals the other program's core: two copies of one test took 10.5 s each
# against 2.9 s alone. A short spin keeps a test alone as fast (3.0 s) and two at once at 4.6 s.
set(LIRACO_TEST_ENVIRONMENT "GOMP_SPINCOUNT=1000")

function(liraco_test name)
  add_executable(${name} ${name}.cpp test_support.cpp)
  # GCC 12 reports false array-bounds errors inside Eigen's SSE code for small dynamic vectors.
  target_compile_options(${name} PRIVATE ${LIRACO_WARNINGS} -Wno-array-bounds)
  target_compile_definitions(${name} PRIVATE LIRACO_SHARED_DATA="${LIRACO_SHARED_DATA}")
  target_link_libraries(${name} PRIVATE liraco_core GTest::gtest_main)
  gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60
                       PROPERTIES ENVIRONMENT "${LIRACO_TEST_ENVIRONMENT}")
endfunction()

liraco_test(test_geometry)
liraco_test(test_io)
liraco_test(test_dataset)
liraco_test(test_index)
liraco_test(test_cost)
liraco_test(test_echo)
liraco_test(test_direction_groups)
liraco_test(test_coverage)
liraco_test(test_calibration)
liraco_test(test_search)
liraco_test(test_motion)
liraco_test(test_time_offset_observability)
liraco_test(test_simulation)
liraco_test(test_hostile_input)
liraco_test(test_uncertainty)
liraco_test(test_layouts)
liraco_test(test_deferred_frames)
liraco_test(test_baselines)
liraco_test(test_certify)
liraco_test(test_grid_reductions)
liraco_test(test_objective_interface)

add_test(NAME cli_bad_input COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_bad_input.sh $<TARGET_FILE:liraco>
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
add_test(NAME cli_round_trip COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_round_trip.sh $<TARGET_FILE:liraco> ${LIRACO_PYTHON}
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
add_test(NAME reference_cost_orr COMMAND ${LIRACO_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/reference_cost.py
         $<TARGET_FILE:liraco> ${LIRACO_SHARED_DATA}/orr-2019-01-10-14-36-48
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(reference_cost_orr PROPERTIES SKIP_RETURN_CODE 77)
add_test(NAME cli_landscape COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_landscape.sh $<TARGET_FILE:liraco> ${LIRACO_PYTHON}
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})

add_test(NAME layering COMMAND ${LIRACO_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_layering.py ${PROJECT_SOURCE_DIR})
add_test(NAME downstream_install COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/downstream_install.sh ${PROJECT_BINARY_DIR})
add_test(NAME trials_match_calibrate COMMAND ${LIRACO_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_trials_match_calibrate.py
         $<TARGET_FILE:liraco> ${LIRACO_SHARED_DATA}/orr-2019-01-10-14-36-48 WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
add_test(NAME analysis_scripts_and_report COMMAND ${LIRACO_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_analysis.py
         $<TARGET_FILE:liraco> WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})

if(LIRACO_PYTHON_MODULE_DIR)
  add_test(NAME python_module COMMAND ${LIRACO_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(python_module PROPERTIES ENVIRONMENT
    "${LIRACO_TEST_ENVIRONMENT};PYTHONPATH=${LIRACO_PYTHON_MODULE_DIR};LIRACO_EXE=$<TARGET_FILE:liraco>;LIRACO_ORR=${LIRACO_SHARED_DATA}/orr-2019-01-10-14-36-48")
endif()

if(LIRACO_MPI AND MPI_C_FOUND AND MPIEXEC_EXECUTABLE)
  add_test(NAME mpi_ranks COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi_ranks.sh $<TARGET_FILE:liraco> ${MPIEXEC_EXECUTABLE}
           ${LIRACO_PYTHON} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endif()

get_directory_property(liraco_script_tests TESTS)
list(REMOVE_ITEM liraco_script_tests python_module)
set_tests_properties(${liraco_script_tests} PROPERTIES ENVIRONMENT "${LIRACO_TEST_ENVIRONMENT}")

add_subdirectory(fuzz)
