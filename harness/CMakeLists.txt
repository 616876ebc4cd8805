add_library(tebench_harness STATIC evaluator.cpp metrics_table.cpp record.cpp registry.cpp solve_command.cpp
            sweep.cpp results.cpp runner.cpp provenance.cpp report.cpp report_run.cpp report_figures.cpp
            report_tables.cpp claims.cpp compare.cpp test_methods.cpp)
target_link_libraries(tebench_harness PUBLIC tebench_method_api nlohmann_json::nlohmann_json)
# Every method library that exists is linked and registered (registry.cpp).
foreach(m bangbang ipopt pmp dp)
  if(TARGET tebench_${m})
    string(TOUPPER ${m} M)
    target_link_libraries(tebench_harness PUBLIC tebench_${m})
    target_compile_definitions(tebench_harness PRIVATE TEBENCH_HAVE_${M})
  endif()
endforeach()

# Provenance compiled in (provenance.json of every run): the top-level CMakeLists sets these.
set_source_files_properties(provenance.cpp PROPERTIES COMPILE_DEFINITIONS
  "TEBENCH_COMPILER=\"${TEBENCH_COMPILER}\";TEBENCH_CXX_FLAGS=\"${TEBENCH_CXX_FLAGS}\";TEBENCH_SOURCE_DIR=\"${TEBENCH_SOURCE_DIR}\";TEBENCH_IPOPT_VERSION=\"${IPOPT_VERSION}\";TEBENCH_NLOPT_VERSION=\"${NLopt_VERSION}\";TEBENCH_SUNDIALS_VERSION=\"${SUNDIALS_VERSION}\";TEBENCH_VERSION=\"${PROJECT_VERSION}\";TEBENCH_BUILD_TYPE=\"${CMAKE_BUILD_TYPE}\"")

# The paper's claims (report.md) are data: the file compiled in is the default, $TEBENCH_CLAIMS overrides it.
set_source_files_properties(claims.cpp PROPERTIES COMPILE_DEFINITIONS
  "TEBENCH_CLAIMS_FILE=\"${CMAKE_CURRENT_SOURCE_DIR}/claims/shiller1996.json\"")

add_executable(tebench main.cpp)
target_link_libraries(tebench PRIVATE tebench_harness CLI11::CLI11)
