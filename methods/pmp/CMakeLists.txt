# Pontryagin indirect shooting (issue 4). CVODE through methods/common/cvode_integrator.h.
add_library(tebench_pmp STATIC pmp.cpp)
target_link_libraries(tebench_pmp PUBLIC tebench_method_api PRIVATE tebench_cvode)
