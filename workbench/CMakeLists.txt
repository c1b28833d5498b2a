# The rockdem program: presets, runs, outputs. Split into a library so tests call it directly.
configure_file(version.h.in ${CMAKE_CURRENT_BINARY_DIR}/version.h @ONLY)

add_library(rockdem_workbench
  assembly_run.cpp
  bench_command.cpp
  calibrate_command.cpp
  calibration.cpp
  checkpoint.cpp
  curve_file.cpp
  distribute.cpp
  figures.cpp
  interrupt.cpp
  micro_run.cpp
  parameters.cpp
  output_files.cpp
  post_peak.cpp
  presets_command.cpp
  live.cpp
  reproduce.cpp
  reproduce_report.cpp
  preset_reader.cpp
  progress.cpp
  report.cpp
  report_common.cpp
  run_summary.cpp
  run_command.cpp
  serve_command.cpp
  scenario.cpp
  session.cpp
  study.cpp
  sweep.cpp
  envelope.cpp
  sweep_command.cpp
  upscaling.cpp
  validate_command.cpp
  vtk_output.cpp
)
add_library(rockdem::workbench ALIAS rockdem_workbench)
target_include_directories(rockdem_workbench PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/.. PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
target_compile_definitions(rockdem_workbench PUBLIC ROCKDEM_PRESET_DIR="${PROJECT_SOURCE_DIR}/presets")
target_link_libraries(rockdem_workbench PUBLIC rockdem::sim rockdem::render nlohmann_json::nlohmann_json
                      PRIVATE Eigen3::Eigen PkgConfig::HTTPLIB PkgConfig::NLOPT rockdem_options)

add_executable(rockdem main.cpp)
target_link_libraries(rockdem PRIVATE rockdem::workbench CLI11::CLI11 rockdem_options)
target_include_directories(rockdem PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
# MPI spreads a command's runs over the ranks of a job (docs/cluster.md); only the program links
# it, so the tests and the Python module do not. Left out of sanitizer builds (its libraries'
# own allocations are no finding of ours).
if(ROCKDEM_MPI_FOUND)
  target_compile_definitions(rockdem_workbench PRIVATE ROCKDEM_MPIEXEC="${MPIEXEC_EXECUTABLE}")  # the bench's MPI case
  target_sources(rockdem PRIVATE mpi_cluster.cpp)
  target_compile_definitions(rockdem PRIVATE ROCKDEM_MPI)
  target_link_libraries(rockdem PRIVATE MPI::MPI_CXX)
endif()
set_target_properties(rockdem PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
