add_library(tebench_harness STATIC evaluator.cpp metrics_table.cpp record.cpp registry.cpp solve_command.cpp
            sweep.cpp results.cpp runner.cpp provenance.cpp report.cpp report_run.cpp report_figures.cpp
            report_tables.cpp claims.cpp compare.cpp reference.cpp tracking.cpp track_command.cpp report_tracking.cpp
            trajectory.cpp work_precision.cpp merge.cpp)
# Every method family of the build (the list TEBENCH_METHODS in methods/CMakeLists.txt).
target_link_libraries(tebench_harness PUBLIC tebench_methods nlohmann_json::nlohmann_json PRIVATE tebench_cvode)

# Provenance compiled in (provenance.json of every run): the top-level CMakeLists sets these.
set_source_files_properties(provenance.cpp PROPERTIES COMPILE_DEFINITIONS
  "TEBENCH_COMPILER=\"${TEBENCH_COMPILER}\";TEBENCH_CXX_FLAGS=\"${TEBENCH_CXX_FLAGS}\";TEBENCH_SOURCE_DIR=\"${TEBENCH_SOURCE_DIR}\";TEBENCH_IPOPT_VERSION=\"${IPOPT_VERSION}\";TEBENCH_NLOPT_VERSION=\"${NLopt_VERSION}\";TEBENCH_SUNDIALS_VERSION=\"${SUNDIALS_VERSION}\";TEBENCH_VERSION=\"${PROJECT_VERSION}\";TEBENCH_BUILD_TYPE=\"${CMAKE_BUILD_TYPE}\"")

# The command line as a function (cli.h), so that a test binary can run it with extra methods
# registered (tests/testing/); tebench itself is main.cpp alone.
add_library(tebench_cli STATIC cli.cpp)
target_link_libraries(tebench_cli PUBLIC tebench_harness PRIVATE CLI11::CLI11)

# The paper's claims (report.md) are data: the file compiled in is the default, $TEBENCH_CLAIMS overrides it.
set_source_files_properties(claims.cpp PROPERTIES COMPILE_DEFINITIONS
  "TEBENCH_CLAIMS_FILE=\"${CMAKE_CURRENT_SOURCE_DIR}/claims/shiller1996.json\"")

add_executable(tebench main.cpp)
target_link_libraries(tebench PRIVATE tebench_cli)
