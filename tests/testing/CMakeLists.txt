# Test-only code: closed forms (header) and the hidden test methods. Only tests and benchmarks
# link tebench_testing; the production tebench binary does not.
add_library(tebench_testing STATIC test_methods.cpp command.cpp)
target_link_libraries(tebench_testing PUBLIC tebench_harness)

# tebench with the test methods registered, for the end-to-end harness tests.
add_executable(tebench-testing tebench_testing_main.cpp)
target_link_libraries(tebench-testing PRIVATE tebench_cli tebench_testing)
