# The DEM core: no rendering, no JSON, no files. Its rooms (docs/architecture.md, "Rooms"),
# lowest first: support, law, model, packing, solvers/explicit, solvers/implicit, lab; one
# library, the one-way rule between its rooms checked by tests/check_layers.py.
add_library(rockdem_sim
  support/parallel.cpp
  support/serialize.cpp
  law/contact_events.cpp
  law/contact_law.cpp
  law/parallel_bond.cpp
  model/assembly.cpp
  model/assembly_fields.cpp
  model/model_check.cpp
  packing/contact_search.cpp
  packing/deposition.cpp
  packing/genesis.cpp
  packing/packing.cpp
  packing/region.cpp
  solvers/explicit/explicit_solver.cpp
  solvers/implicit/implicit_evaluation.cpp
  solvers/implicit/implicit_newton.cpp
  solvers/implicit/implicit_path.cpp
  solvers/implicit/implicit_solver.cpp
  solvers/implicit/multigrid.cpp
  lab/curve_metrics.cpp
  lab/excavation.cpp
  lab/micromodel.cpp
  lab/opening_stress.cpp
  lab/run_state.cpp
  lab/uniaxial_test.cpp
  lab/vessel_release.cpp
)
add_library(rockdem::sim ALIAS rockdem_sim)
rockdem_include_root(rockdem_sim sim)
find_package(Threads REQUIRED)
target_link_libraries(rockdem_sim PUBLIC Threads::Threads PRIVATE box2d::box2d Eigen3::Eigen rockdem_umfpack rockdem_options)
