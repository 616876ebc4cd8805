# Time-optimal bang-bang integrator (eps2 = 0): CVODE (Adams, fixed-point iteration, root finding).
add_library(tebench_bangbang STATIC bangbang.cpp)
target_link_libraries(tebench_bangbang PUBLIC tebench_method_api PRIVATE tebench_cvode)
