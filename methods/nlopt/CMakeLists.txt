# The low-dimensional spline method solved by NLopt (issue 14). NLopt's headers stay private.
add_library(tebench_nlopt STATIC nlopt_method.cpp transcription.cpp)
target_link_libraries(tebench_nlopt PUBLIC tebench_method_api PRIVATE NLopt::nlopt)
# The registry includes methods/nlopt/nlopt_method.h (methods/nlopt/nlopt.h would shadow NLopt's).
set_property(TARGET tebench_nlopt PROPERTY TEBENCH_METHOD_HEADER nlopt_method.h)
