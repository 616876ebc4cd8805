# The common method interface, then one library per method family.
add_library(tebench_method_api STATIC common/method.cpp common/options.cpp)
target_link_libraries(tebench_method_api PUBLIC tebench_problems)
# The one CVODE wrapper (pmp, bangbang); SUNDIALS headers stay private to it.
add_library(tebench_cvode STATIC common/cvode_integrator.cpp)
target_link_libraries(tebench_cvode PRIVATE SUNDIALS::cvode SUNDIALS::nvecserial SUNDIALS::sunmatrixdense
                                            SUNDIALS::sunlinsoldense)

foreach(m bangbang ipopt pmp dp)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${m}/CMakeLists.txt)
    add_subdirectory(${m})
  endif()
endforeach()
