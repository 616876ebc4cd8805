add_library(tebench_problems STATIC
  robot_model.cpp planar2r.cpp point_mass.cpp paths.cpp cartesian_paths.cpp path_problem.cpp problem_file.cpp
  serial_chain.cpp urdf_chain.cpp input_file.cpp)
target_link_libraries(tebench_problems PUBLIC Eigen3::Eigen PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(tebench_problems PRIVATE
  TEBENCH_CATALOGUE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/catalogue")

# urdfdom parses URDF files (urdf_chain.cpp only). Its CMake config is unreliable on Debian 12, so
# the library and headers are found directly (../shared/design/deps.md).
find_library(URDFDOM_MODEL_LIBRARY urdfdom_model REQUIRED)
find_path(URDFDOM_INCLUDE_DIR urdf_parser/urdf_parser.h REQUIRED)
find_path(URDFDOM_HEADERS_INCLUDE_DIR urdf_model/model.h REQUIRED)
target_include_directories(tebench_problems SYSTEM PRIVATE ${URDFDOM_INCLUDE_DIR} ${URDFDOM_HEADERS_INCLUDE_DIR})
target_link_libraries(tebench_problems PRIVATE ${URDFDOM_MODEL_LIBRARY})
