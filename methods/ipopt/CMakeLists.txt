# Ipopt transcriptions: `ipopt` (path-coordinate, convex) and `ipopt-time` (time-domain
# Hermite-Simpson collocation). Ipopt's headers stay private to this library.
add_library(tebench_ipopt STATIC ipopt.cpp path_nlp.cpp time_nlp.cpp ipopt_solver.cpp limit_check.cpp)
target_link_libraries(tebench_ipopt PUBLIC tebench_method_api PRIVATE PkgConfig::IPOPT)
# Two methods from this folder (methods/CMakeLists.txt registers both).
set_property(TARGET tebench_ipopt PROPERTY TEBENCH_METHOD_INFOS ipoptMethodInfo ipoptTimeMethodInfo)
