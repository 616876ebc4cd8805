add_library(tebench_harness STATIC evaluator.cpp record.cpp registry.cpp solve_command.cpp)
target_link_libraries(tebench_harness PUBLIC tebench_method_api nlohmann_json::nlohmann_json)
# Every method library that exists is linked and registered (registry.cpp).
foreach(m bangbang ipopt pmp dp)
  if(TARGET tebench_${m})
    string(TOUPPER ${m} M)
    target_link_libraries(tebench_harness PUBLIC tebench_${m})
    target_compile_definitions(tebench_harness PRIVATE TEBENCH_HAVE_${M})
  endif()
endforeach()

add_executable(tebench main.cpp)
target_link_libraries(tebench PRIVATE tebench_harness CLI11::CLI11)
