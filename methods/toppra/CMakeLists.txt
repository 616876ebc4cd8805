# TOPP-RA, time-optimal path parameterisation by reachability analysis (issue 14). No third-party
# solver: each step is a two-variable LP solved exactly in the library itself.
add_library(tebench_toppra STATIC toppra.cpp)
target_link_libraries(tebench_toppra PUBLIC tebench_method_api)
