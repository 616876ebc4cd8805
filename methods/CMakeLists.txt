# The common method interface, then one library per method family.
add_library(tebench_method_api STATIC common/method.cpp common/options.cpp)
target_link_libraries(tebench_method_api PUBLIC tebench_problems)

foreach(m bangbang ipopt pmp dp)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${m}/CMakeLists.txt)
    add_subdirectory(${m})
  endif()
endforeach()
