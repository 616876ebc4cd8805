# Dynamic programming over the phase-plane grid (issue 5). No third-party solver: threads are safe.
add_library(tebench_dp STATIC dp.cpp)
target_link_libraries(tebench_dp PUBLIC tebench_method_api Threads::Threads)
