# Pontryagin indirect shooting (issue 4). SUNDIALS headers stay private to this library.
add_library(tebench_pmp STATIC pmp.cpp)
target_link_libraries(tebench_pmp PUBLIC tebench_method_api
  PRIVATE SUNDIALS::cvode SUNDIALS::nvecserial SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense)
