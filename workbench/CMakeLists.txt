# The rockdem program in rooms (docs/architecture.md, "Rooms"), one library each, lowest first:
#   system   interrupts, progress, output files, tasks over MPI ranks, number formatting
#   preset   the typed preset, its parameters' declarations, reading and refusing presets
#   run      specimens, the run loops, measures, checkpoints: what a run does, in memory
#   output   files and pictures of a run: curves, result.json, figures, VTK, reports
#   studies  runs of many presets: sweeps, studies, envelopes, calibration, upscaling, the paper
#   live     the interactive session and the live workbench
#   cli      one file per command; main.cpp is the program
# A room links only the rooms below it, and sees only their headers (rockdem_include_root), so
# an include that points up fails to compile; tests/check_layers.py checks the same in ctest.
configure_file(system/version.h.in ${PROJECT_BINARY_DIR}/include-roots/generated/workbench/system/version.h @ONLY)

function(rockdem_room room)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "SOURCES;PUBLIC;PRIVATE")
  list(TRANSFORM arg_SOURCES PREPEND ${room}/)
  add_library(rockdem_${room} ${arg_SOURCES})
  add_library(rockdem::${room} ALIAS rockdem_${room})
  rockdem_include_root(rockdem_${room} workbench/${room})
  target_link_libraries(rockdem_${room} PUBLIC ${arg_PUBLIC} PRIVATE ${arg_PRIVATE} rockdem_options)
endfunction()

rockdem_room(system SOURCES distribute.cpp formatting.cpp interrupt.cpp output_files.cpp progress.cpp
             PUBLIC rockdem::sim nlohmann_json::nlohmann_json)
target_include_directories(rockdem_system PUBLIC ${PROJECT_BINARY_DIR}/include-roots/generated)
rockdem_room(preset SOURCES curve_file.cpp law_scaling.cpp parameters.cpp preset_files.cpp preset_reader.cpp region_reader.cpp scenario.cpp
                            scenario_reader.cpp
             PUBLIC rockdem::system PRIVATE rockdem::render)
target_compile_definitions(rockdem_preset PUBLIC ROCKDEM_PRESET_DIR="${PROJECT_SOURCE_DIR}/presets")
rockdem_room(run SOURCES assembly_curve.cpp assembly_run.cpp assembly_summary.cpp checkpoint.cpp excavation_run.cpp micro_run.cpp post_peak.cpp
                         run_summary.cpp specimen.cpp
             PUBLIC rockdem::preset)
rockdem_room(output SOURCES assembly_outputs.cpp excavation_outputs.cpp figures.cpp micro_outputs.cpp report.cpp run_folder.cpp vtk_output.cpp
             PUBLIC rockdem::run rockdem::render)
rockdem_room(studies SOURCES calibration.cpp envelope.cpp law_comparison.cpp reproduce.cpp reproduce_report.cpp study.cpp sweep.cpp upscaling.cpp
             PUBLIC rockdem::output PRIVATE Eigen3::Eigen PkgConfig::NLOPT)
rockdem_room(live SOURCES http_server.cpp live.cpp session.cpp PUBLIC rockdem::studies PRIVATE PkgConfig::MICROHTTPD)
rockdem_room(cli SOURCES bench_command.cpp calibrate_command.cpp presets_command.cpp reproduce_command.cpp run_command.cpp
                         serve_command.cpp sweep_command.cpp validate_command.cpp workbench_command.cpp
             PUBLIC rockdem::live)
# The whole workbench, for the tests (which call the commands too).
add_library(rockdem_workbench INTERFACE)
add_library(rockdem::workbench ALIAS rockdem_workbench)
target_link_libraries(rockdem_workbench INTERFACE rockdem::cli)

add_executable(rockdem cli/main.cpp)
target_link_libraries(rockdem PRIVATE rockdem::cli CLI11::CLI11 rockdem_options)
# MPI spreads a command's runs over the ranks of a job (docs/cluster.md); only the program links
# it, so the tests and the Python module do not. Left out of sanitizer builds (its libraries'
# own allocations are no finding of ours).
if(ROCKDEM_MPI_FOUND)
  target_compile_definitions(rockdem_cli PRIVATE ROCKDEM_MPIEXEC="${MPIEXEC_EXECUTABLE}")  # the bench's MPI case
  target_sources(rockdem PRIVATE system/mpi_cluster.cpp)
  target_compile_definitions(rockdem PRIVATE ROCKDEM_MPI)
  target_link_libraries(rockdem PRIVATE MPI::MPI_CXX)
endif()
set_target_properties(rockdem PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
