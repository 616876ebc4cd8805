add_library(tebench_problems STATIC
  robot_model.cpp planar2r.cpp point_mass.cpp paths.cpp cartesian_paths.cpp path_problem.cpp problem_file.cpp)
target_link_libraries(tebench_problems PUBLIC Eigen3::Eigen PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(tebench_problems PRIVATE
  TEBENCH_CATALOGUE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/catalogue")
