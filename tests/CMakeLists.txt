# One GoogleTest executable per *_test.cpp file (each module's tests, added as it lands).
include(GoogleTest)
add_subdirectory(testing)
file(GLOB TEBENCH_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(src ${TEBENCH_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE tebench_testing GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE TEBENCH_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
                                             TEBENCH_BINARY_DIR="${CMAKE_BINARY_DIR}"
                                             TEBENCH_TESTING_BINARY="$<TARGET_FILE:tebench-testing>"
                                             $<$<BOOL:${TEBENCH_SANITIZE}>:TEBENCH_SANITIZER_BUILD>)
  # A hung test fails after 10 minutes instead of stalling CI (the slowest, a block of the random
  # regression, takes ~100 s). Those blocks are most of the Release pass: a high COST makes a
  # fresh ctest (no timings of an earlier run yet) start them first and fill the end with the
  # short tests, instead of leaving one core idle behind the last block.
  set(cost 0)
  if(name STREQUAL "random_regression_test")
    set(cost 1000)
  endif()
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 COST ${cost})
  # Tests that run the command line need it built first.
  add_dependencies(${name} tebench tebench-testing)
endforeach()

# serial_chain_test checks the recursive dynamics against KDL, an independent implementation
# (test-only dependency; Debian's orocos_kdl config defines variables, no imported target).
if(TARGET serial_chain_test)
  find_package(orocos_kdl REQUIRED CONFIG)
  target_include_directories(serial_chain_test SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
  target_link_libraries(serial_chain_test PRIVATE ${orocos_kdl_LIBRARIES})
endif()

# Seeded random problems for the randomised regression (tests/testing/random_problems.h); a
# library so that benchmarks can draw the same cases.
add_library(tebench_random_problems STATIC testing/random_problems.cpp)
target_link_libraries(tebench_random_problems PUBLIC tebench_problems PRIVATE nlohmann_json::nlohmann_json)
foreach(t random_regression_test bangbang_test)
  if(TARGET ${t})
    target_link_libraries(${t} PRIVATE tebench_random_problems)
  endif()
endforeach()

# A one-node Slurm cluster on localhost runs the quick sweep as a job array of 3 shards plus the
# merge, compared with an unsharded run (scripts/slurm/try-local.sh, docs/cluster.md; ~35 s).
# Skipped (exit 77) without root or without Debian's slurm-wlm and munge; not in the sanitizer
# build (the quick sweep's real methods there take minutes, and the scripts are the same).
if(NOT TEBENCH_SANITIZE)
  add_test(NAME slurm_local_cluster COMMAND ${CMAKE_SOURCE_DIR}/scripts/slurm/try-local.sh $<TARGET_FILE:tebench>)
  set_tests_properties(slurm_local_cluster PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
endif()
