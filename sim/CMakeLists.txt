# The DEM core: no rendering, no JSON, no files.
add_library(rockdem_sim
  assembly.cpp
  assembly_fields.cpp
  contact_events.cpp
  contact_law.cpp
  contact_search.cpp
  curve_metrics.cpp
  deposition.cpp
  explicit_solver.cpp
  implicit_evaluation.cpp
  implicit_newton.cpp
  implicit_path.cpp
  implicit_solver.cpp
  micromodel.cpp
  multigrid.cpp
  model_check.cpp
  packing.cpp
  parallel.cpp
  run_state.cpp
  serialize.cpp
  uniaxial_test.cpp
)
add_library(rockdem::sim ALIAS rockdem_sim)
target_include_directories(rockdem_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
find_package(Threads REQUIRED)
target_link_libraries(rockdem_sim PUBLIC Threads::Threads PRIVATE box2d::box2d Eigen3::Eigen rockdem_umfpack rockdem_options)
