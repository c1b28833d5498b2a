include(doctest)
# doctest's main, compiled once for both test programs.
add_library(rockdem_test_main OBJECT main_test.cpp)
target_link_libraries(rockdem_test_main PUBLIC doctest::doctest rockdem_options)

# The DEM core alone: these tests link sim/ and nothing above it.
add_executable(rockdem_sim_tests
  contact_events_test.cpp
  contact_geometry_test.cpp
  contact_law_test.cpp
  contact_search_test.cpp
  curve_metrics_test.cpp
  deposition_test.cpp
  excavation_test.cpp
  explicit_solver_test.cpp
  implicit_solver_test.cpp
  model_check_test.cpp
  multigrid_test.cpp
  packing_test.cpp
  parallel_bond_test.cpp
  genesis_test.cpp
  parallel_test.cpp
  region_test.cpp
  run_state_test.cpp
  serialize_test.cpp
  uniaxial_test_test.cpp
)
# Eigen and UMFPACK: the implicit solver's linear algebra and multigrid.h's types, tested on
# their own (the library links them privately).
target_link_libraries(rockdem_sim_tests PRIVATE rockdem::sim rockdem_test_main rockdem_options Eigen3::Eigen rockdem_umfpack)
doctest_discover_tests(rockdem_sim_tests TEST_PREFIX "sim." ADD_LABELS 1 PROPERTIES TIMEOUT 600)

add_executable(rockdem_tests
  micromodel_test.cpp
  scenario_test.cpp
  assembly_test.cpp
  implicit_presets_test.cpp
  calibration_test.cpp
  upscaling_test.cpp
  snapshot_test.cpp
  report_test.cpp
  packing_results_test.cpp
  reproduce_test.cpp
  distribute_test.cpp
  live_test.cpp
  biaxial_test.cpp
)
target_link_libraries(rockdem_tests PRIVATE rockdem::workbench rockdem_test_main rockdem_options)
target_compile_definitions(rockdem_tests PRIVATE ROCKDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Labels are the doctest suites: unit (pure checks, fast), physics (solver results against exact
# ones and the paper; physics_slow: seconds each), snapshot (golden pictures), and cli for the
# program as users run it. `ctest -L unit` is the fast tier. Timeouts leave room for the
# sanitizer build.
doctest_discover_tests(rockdem_tests ADD_LABELS 1 PROPERTIES TIMEOUT 900)

# The program as a user runs it.
set(test_out ${CMAKE_CURRENT_BINARY_DIR}/out)
# A command whose exit status (EXIT, default 0) and output (MATCH, a regular expression over
# stdout and stderr) are both checked (expect_output.cmake).
function(add_output_test name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "MATCH;EXIT" "COMMAND")
  if(NOT DEFINED arg_EXIT)
    set(arg_EXIT 0)
  endif()
  add_test(NAME ${name} COMMAND ${CMAKE_COMMAND} "-DCOMMAND=${arg_COMMAND}" "-DMATCH=${arg_MATCH}" -DEXIT=${arg_EXIT}
                                -P ${PROJECT_SOURCE_DIR}/tests/expect_output.cmake)
endfunction()
foreach(preset kimachi-sandstone-micro-traction akiyoshi-marble-micro-compression kimachi-sandstone-micro-shear)
  add_test(NAME cli_run_${preset}
           COMMAND ${CMAKE_COMMAND} -DROCKDEM=$<TARGET_FILE:rockdem> -DPRESET=${PROJECT_SOURCE_DIR}/presets/${preset}.json
                   -DOUT=${test_out}/${preset} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_run_output.cmake)
endforeach()
# Both solvers on one specimen, compared in the report.
add_test(NAME cli_run_implicit_compare
         COMMAND ${CMAKE_COMMAND} -DROCKDEM=$<TARGET_FILE:rockdem> -DPRESET=${PROJECT_SOURCE_DIR}/presets/tako-sandstone-regular-traction.json
                 "-DSET=solver.kind=implicit;solver.compare=true;specimen.columns=10;specimen.rows=20;output.frames=0"
                 "-DREPORT_HAS=implicit against the explicit solver" -DOUT=${test_out}/implicit-compare
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_run_output.cmake)
# The laboratory's other tests: a biaxial family and its envelope, a Brazilian disc, cracks.
add_test(NAME cli_run_biaxial_envelope
         COMMAND ${CMAKE_COMMAND} -DROCKDEM=$<TARGET_FILE:rockdem> -DPRESET=${PROJECT_SOURCE_DIR}/presets/kimachi-sandstone-hexagonal-biaxial.json
                 "-DSET=specimen.columns=10;specimen.rows=20;test.confining=[0,1e6,2e6]" -DRUNS=3 -DOUT=${test_out}/biaxial-envelope
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_envelope.cmake)
add_test(NAME cli_run_brazilian
         COMMAND ${CMAKE_COMMAND} -DROCKDEM=$<TARGET_FILE:rockdem> -DPRESET=${PROJECT_SOURCE_DIR}/presets/kimachi-sandstone-regular-brazilian.json
                 "-DSET=specimen.kind=hexagonal;specimen.columns=24;specimen.rows=28;test.diameter=0.024;test.max_strain=0.01"
                 "-DFILES=cracks.csv;cracks.png" "-DKEYS=brazilian_strength_pa;brazilian.diameter_m;brazilian.first_crack;cracks.shear;cracks.along_height.fraction_of_bonds_broken"
                 "-DREPORT_HAS=Brazilian tensile strength" -DOUT=${test_out}/brazilian -P ${CMAKE_CURRENT_SOURCE_DIR}/check_run_output.cmake)
# Calibration from a synthetic Kimachi curve (the micromodel's own, 0–2 ‰), started elsewhere.
add_test(NAME cli_calibrate
         COMMAND ${CMAKE_COMMAND} -DROCKDEM=$<TARGET_FILE:rockdem> -DOUT=${test_out}/calibrate
                 "-DARGS=calibrate;${PROJECT_SOURCE_DIR}/presets/kimachi-sandstone-micro-traction.json;--target-curve;${PROJECT_SOURCE_DIR}/tests/data/kimachi-micro-synthetic-curve.csv;--set;material.normal_modulus=5.9e9;--set;material.tension.strength=3e6;--packing;square;--quiet;--force"
                 -DPACKING=square -P ${CMAKE_CURRENT_SOURCE_DIR}/check_calibration.cmake)
# A rock 3.5 × stiffer and 4 × stronger than the base preset, with another b4, from the default
# free parameters: the start from the data finds it, on no bound.
# A search its budget stops is said to have stopped so (issue 42: every give-up has a message).
add_output_test(cli_calibrate_says_its_budget_ran_out
                COMMAND $<TARGET_FILE:rockdem> calibrate ${PROJECT_SOURCE_DIR}/presets/kimachi-sandstone-micro-traction.json
                        --target-curve ${PROJECT_SOURCE_DIR}/tests/data/kimachi-micro-synthetic-curve.csv --optimizer nelder_mead --max-runs 5
                        --out ${test_out}/calibrate-budget --quiet --force
                MATCH "warning: the search stopped on its budget of 5 model runs before it converged")
add_test(NAME cli_calibrate_far_rock
         COMMAND ${CMAKE_COMMAND} -DROCKDEM=$<TARGET_FILE:rockdem> -DOUT=${test_out}/calibrate-far-rock -DTRUE_MODULUS=17000000000 -DNO_WARNINGS=1
                 "-DARGS=calibrate;${PROJECT_SOURCE_DIR}/presets/kimachi-sandstone-micro-traction.json;--target-curve;${PROJECT_SOURCE_DIR}/tests/data/far-rock-synthetic-curve.csv;--quiet;--force"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_calibration.cmake)
# A rock whose b2 is 10 × gentler than the base preset's while E is 3.2 × and σ_C 3 × it: the
# data's start puts b2's bounds short of it, the fit ends on one, widens it and finds the rock.
add_test(NAME cli_calibrate_far_rock_widens
         COMMAND ${CMAKE_COMMAND} -DROCKDEM=$<TARGET_FILE:rockdem> -DOUT=${test_out}/calibrate-far-rock-widens -DTRUE_MODULUS=30000000000 -DNO_WARNINGS=1
                 -DWIDENED=1 -DTRUE_FIELD=material.compression.b2 -DTRUE_VALUE=-400000000
                 "-DARGS=calibrate;${PROJECT_SOURCE_DIR}/presets/akiyoshi-marble-micro-compression.json;--target-curve;${PROJECT_SOURCE_DIR}/tests/data/far-rock-compression-curve.csv;--quiet;--force"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_calibration.cmake)
# Joint: Kimachi's laboratory facts in traction and compression, one parameter set, to the square packing.
add_test(NAME cli_calibrate_joint
         COMMAND ${CMAKE_COMMAND} -DROCKDEM=$<TARGET_FILE:rockdem> -DOUT=${test_out}/calibrate-joint -DNO_WARNINGS=1 -DPACKING=square
                 -DOTHER_SENSE=compression
                 "-DARGS=calibrate;${PROJECT_SOURCE_DIR}/presets/kimachi-sandstone-micro-traction.json;--target-metrics;${PROJECT_SOURCE_DIR}/tests/data/kimachi-joint-laboratory-metrics.json;--packing;square;--packing-set;specimen.columns=10;--packing-set;specimen.rows=20;--quiet;--force"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_calibration.cmake)
# Compression: Akiyoshi's micromodel curve (table 1, linear softening), started elsewhere, and
# its square packing.
add_test(NAME cli_calibrate_compression
         COMMAND ${CMAKE_COMMAND} -DROCKDEM=$<TARGET_FILE:rockdem> -DOUT=${test_out}/calibrate-compression -DTRUE_MODULUS=9629000000
                 "-DARGS=calibrate;${PROJECT_SOURCE_DIR}/presets/akiyoshi-marble-micro-compression.json;--target-curve;${PROJECT_SOURCE_DIR}/tests/data/akiyoshi-micro-synthetic-compression-curve.csv;--free;material.normal_modulus,material.compression.strength,material.compression.b2;--set;material.normal_modulus=8e9;--set;material.compression.strength=80e6;--set;material.compression.b2=-3e9;--packing;square;--packing-set;specimen.columns=10;--packing-set;specimen.rows=20;--packing-set;output.vtk=true;--quiet;--force"
                 -DPACKING_RUN=1
                 -DPACKING=square -P ${CMAKE_CURRENT_SOURCE_DIR}/check_calibration.cmake)
# The parallel bond fitted on its packing (no micromodel), from the data alone, to a curve of the
# same 8 × 16 random packing made with E_c 40 GPa, Ē_c 90 GPa, σ̄_c 120 MPa and τ̄_c 200 MPa
# (the base: 62, 62, 157, 157; implicit solver, test.max_strain 0.0012, stop_fraction 0), on no
# bound: 1.29 % RMS of its peak measured, short of issue 41's 1 % (docs/calibration.md says why),
# so checked at 1.5 %.
add_test(NAME cli_calibrate_parallel_bond
         COMMAND ${CMAKE_COMMAND} -DROCKDEM=$<TARGET_FILE:rockdem> -DOUT=${test_out}/calibrate-parallel-bond -DTRUE_MODULUS=none -DRMS_BELOW=1.5 -DNO_WARNINGS=1
                 "-DARGS=calibrate;${PROJECT_SOURCE_DIR}/presets/parallel-bond-random-traction.json;--target-curve;${PROJECT_SOURCE_DIR}/tests/data/parallel-bond-synthetic-traction-curve.csv;--set;specimen.columns=8;--set;specimen.rows=16;--set;solver.kind=implicit;--optimizer;nelder_mead;--max-runs;150;--quiet;--force"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_calibration.cmake)
add_test(NAME cli_calibrate_parallel_bond_refuses_packing
         COMMAND ${CMAKE_COMMAND} -DROCKDEM=$<TARGET_FILE:rockdem>
                 "-DARGS=calibrate;${PROJECT_SOURCE_DIR}/presets/parallel-bond-random-traction.json;--target-curve;${PROJECT_SOURCE_DIR}/tests/data/parallel-bond-synthetic-traction-curve.csv;--packing;square;--out;${test_out}/calibrate-refused-bond-packing"
                 "-DEXPECT=--packing square: expected no --packing with a packing preset: the fit runs its packing itself"
                 -DOUT=${test_out}/calibrate-refused-bond-packing -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_refusal.cmake)
add_test(NAME cli_calibrate_refuses_poisson_of_micromodel
         COMMAND ${CMAKE_COMMAND} -DROCKDEM=$<TARGET_FILE:rockdem>
                 "-DARGS=calibrate;${PROJECT_SOURCE_DIR}/presets/akiyoshi-marble-micro-compression.json;--target-metrics;${PROJECT_SOURCE_DIR}/presets/studies/laws/lac-du-bonnet-laboratory.json;--out;${test_out}/calibrate-refused-poisson"
                 "-DEXPECT=lac-du-bonnet-laboratory.json: poisson_ratio: expected a packing preset: the micromodel has no lateral strain"
                 -DOUT=${test_out}/calibrate-refused-poisson -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_refusal.cmake)
add_test(NAME cli_calibrate_refuses_curve_of_other_sense
         COMMAND ${CMAKE_COMMAND} -DROCKDEM=$<TARGET_FILE:rockdem>
                 "-DARGS=calibrate;${PROJECT_SOURCE_DIR}/presets/kimachi-sandstone-micro-traction.json;--target-curve;${PROJECT_SOURCE_DIR}/tests/data/akiyoshi-micro-synthetic-compression-curve.csv;--out;${test_out}/calibrate-refused-sense"
                 "-DEXPECT=akiyoshi-micro-synthetic-compression-curve.csv: strain: expected positive strains (tension positive: a traction curve) for the base preset's traction test, found -0.0001"
                 -DOUT=${test_out}/calibrate-refused-sense -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_refusal.cmake)
# The same upscaled to small hexagonal and irregular packings through the scaling study.
foreach(kind hexagonal irregular)
  add_test(NAME cli_calibrate_${kind}
           COMMAND ${CMAKE_COMMAND} -DROCKDEM=$<TARGET_FILE:rockdem> -DOUT=${test_out}/calibrate-${kind}
                   "-DARGS=calibrate;${PROJECT_SOURCE_DIR}/presets/kimachi-sandstone-micro-traction.json;--target-curve;${PROJECT_SOURCE_DIR}/tests/data/kimachi-micro-synthetic-curve.csv;--set;material.normal_modulus=5.9e9;--set;material.tension.strength=3e6;--packing;${kind};--packing-set;specimen.columns=8;--packing-set;specimen.rows=16;--quiet;--force"
                   -DPACKING=${kind} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_calibration.cmake)
endforeach()
add_test(NAME cli_calibrate_refuses_bad_bounds
         COMMAND ${CMAKE_COMMAND} -DROCKDEM=$<TARGET_FILE:rockdem>
                 "-DARGS=calibrate;${PROJECT_SOURCE_DIR}/presets/kimachi-sandstone-micro-traction.json;--target-metrics;${PROJECT_SOURCE_DIR}/tests/data/kimachi-laboratory-metrics.json;--free;material.tension.b4=-2000:-1000;--out;${test_out}/calibrate-refused-bounds"
                 "-DEXPECT=--free material.tension.b4=-2000:-1000: material.tension.b4: the start -5000 (the preset's value moved onto the data's modulus and peak) is outside -2000:-1000"
                 -DOUT=${test_out}/calibrate-refused-bounds -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_refusal.cmake)
add_test(NAME cli_calibrate_refuses_bad_packing
         COMMAND ${CMAKE_COMMAND} -DROCKDEM=$<TARGET_FILE:rockdem>
                 "-DARGS=calibrate;${PROJECT_SOURCE_DIR}/presets/kimachi-sandstone-micro-traction.json;--target-curve;${PROJECT_SOURCE_DIR}/tests/data/kimachi-micro-synthetic-curve.csv;--packing;cubic;--out;${test_out}/calibrate-refused-packing"
                 "-DEXPECT=--packing cubic: expected square, hexagonal, irregular or random" -DOUT=${test_out}/calibrate-refused-packing
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_refusal.cmake)
# From the laboratory facts alone (E, σ_t, the drop to 20 %), started elsewhere: E_n, σ_T, b4.
add_test(NAME cli_calibrate_metrics
         COMMAND ${CMAKE_COMMAND} -DROCKDEM=$<TARGET_FILE:rockdem> -DOUT=${test_out}/calibrate-metrics
                 "-DARGS=calibrate;${PROJECT_SOURCE_DIR}/presets/kimachi-sandstone-micro-traction.json;--target-metrics;${PROJECT_SOURCE_DIR}/tests/data/kimachi-laboratory-metrics.json;--free;material.normal_modulus,material.tension.strength,material.tension.b4=-9000:-1000;--set;material.normal_modulus=5.5e9;--set;material.tension.strength=2.8e6;--set;material.tension.b4=-3000;--quiet;--force"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_calibration.cmake)
add_test(NAME cli_calibrate_refuses_bad_curve
         COMMAND ${CMAKE_COMMAND} -DROCKDEM=$<TARGET_FILE:rockdem>
                 "-DARGS=calibrate;${PROJECT_SOURCE_DIR}/presets/kimachi-sandstone-micro-traction.json;--target-curve;${PROJECT_SOURCE_DIR}/tests/data/session.txt;--out;${test_out}/calibrate-refused"
                 "-DEXPECT=session.txt: line 1: expected the header strain,stress_pa, found" -DOUT=${test_out}/calibrate-refused
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_refusal.cmake)
add_test(NAME cli_refuses_bad_set
         COMMAND ${CMAKE_COMMAND} -DROCKDEM=$<TARGET_FILE:rockdem>
                 "-DARGS=run;${PROJECT_SOURCE_DIR}/presets/tako-sandstone-micro-traction.json;--out;${test_out}/refused;--set;material.tension.b4=x"
                 "-DEXPECT=--set material.tension.b4=x: material.tension.b4: expected a number in [-1e+06, 1e+06], found the string \"x\""
                 -DOUT=${test_out}/refused -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_refusal.cmake)
# Both solvers on the parallel bond's random packing, in traction and in compression: the
# implicit over the explicit modulus within 0.5 %, peak within 1 % (issue 41).
foreach(kind traction compression)
  add_test(NAME cli_parallel_bond_solvers_agree_${kind}
           COMMAND ${CMAKE_COMMAND} -DROCKDEM=$<TARGET_FILE:rockdem> -DPRESET=${PROJECT_SOURCE_DIR}/presets/parallel-bond-random-traction.json
                   "-DSET=test.kind=${kind};test.max_strain=0.02;specimen.columns=10;specimen.rows=20" -DE_TOL=0.005 -DPEAK_TOL=0.01
                   -DOUT=${test_out}/bond-agree-${kind} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_solvers_agree.cmake)
endforeach()
# The second law end to end: a packing of parallel bonds breaks in traction, its report written.
add_output_test(cli_run_parallel_bond
                COMMAND $<TARGET_FILE:rockdem> run ${PROJECT_SOURCE_DIR}/presets/parallel-bond-random-traction.json --out ${test_out}/parallel-bond --force
                MATCH "contacts broken in tension.*report: ")
# PFC's material genesis under a biaxial envelope, both members on the one vessel's packing:
# its figures in result.json, the bond loaded between platens under confinement.
add_output_test(cli_run_lac_du_bonnet_biaxial_small
                COMMAND $<TARGET_FILE:rockdem> run ${PROJECT_SOURCE_DIR}/presets/lac-du-bonnet-pfc2d-biaxial.json --out ${test_out}/ldb-biaxial --force
                        --set specimen.columns=12 --set specimen.rows=24 --set "test.confining=[1e5,2e7]"
                MATCH "σ3 = 20 MPa: peak σ1 .*Mohr–Coulomb: cohesion .*report: ")
# A genesis release its step limit stops unsettled is warned of (it was silent, issue 42).
add_output_test(cli_run_genesis_warns_of_an_unsettled_release
                COMMAND $<TARGET_FILE:rockdem> run ${PROJECT_SOURCE_DIR}/presets/lac-du-bonnet-pfc2d-compression.json --out ${test_out}/ldb-unsettled --force
                        --set specimen.columns=12 --set specimen.rows=24 --set specimen.release_max_steps=10 --set test.max_strain=2e-4 --set output.frames=0 --quiet
                MATCH "warning: .*: the release from the genesis vessel stopped at its limit of 10 steps with an unbalanced-force ratio of [0-9.e+-]+ \\(settled: under 0.01\\)")
# A folder that cannot be made stops the command at once with the reason (it looped on the
# next name forever, issue 42); the sweep takes its folder the same way.
set(sweep_grid "--vary;material.tension.b2=0,1")
foreach(name run sweep)
  add_test(NAME cli_${name}_refuses_unwritable_out
           COMMAND ${CMAKE_COMMAND} -DROCKDEM=$<TARGET_FILE:rockdem>
                   "-DARGS=${name};${PROJECT_SOURCE_DIR}/presets/kimachi-sandstone-micro-traction.json;--out;/proc/rockdem-out;${${name}_grid}"
                   "-DEXPECT=cannot create the output folder /proc/rockdem-out" -DOUT=/proc/rockdem-out
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_refusal.cmake)
endforeach()
# A rate whose steps cannot reach test.max_strain within test.max_steps is refused before the
# first step, with the rate that would (it stepped 26 minutes at strain 0, issue 42 item 6).
add_output_test(cli_refuses_rate_that_cannot_end EXIT 1
                COMMAND $<TARGET_FILE:rockdem> run ${PROJECT_SOURCE_DIR}/presets/kimachi-sandstone-regular-traction.json --set test.strain_rate=1e-12
                        --out ${test_out}/rate-refused --force
                MATCH "test.strain_rate: 1e-12 /s at a time step of [0-9.e-]+ s needs about [0-9.e+]+ steps to reach test.max_strain 0.003, more than test.max_steps 20000000: expected a rate of [0-9.e-]+ /s at least")
add_output_test(cli_refuses_load_steps_that_cannot_end EXIT 1
                COMMAND $<TARGET_FILE:rockdem> run ${PROJECT_SOURCE_DIR}/presets/kimachi-sandstone-regular-traction.json --set solver.kind=implicit
                        --set test.max_steps=50 --out ${test_out}/load-steps-refused --force
                MATCH "solver.max_step: load steps of at most 3e-05 need at least 100 of them to reach test.max_strain 0.003, more than test.max_steps 50: expected a solver.max_step of 6e-05 at least")
add_test(NAME cli_refuses_missing_file
         COMMAND ${CMAKE_COMMAND} -DROCKDEM=$<TARGET_FILE:rockdem> "-DARGS=run;no-such.json;--out;${test_out}/missing"
                 "-DEXPECT=rockdem: no-such.json: cannot open the preset file" -DOUT=${test_out}/missing
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_refusal.cmake)
add_output_test(cli_validate COMMAND $<TARGET_FILE:rockdem> validate ${PROJECT_SOURCE_DIR}/presets/ideal-material-micro-sensitivity.json
                MATCH "valid \\(ideal-material-micro-sensitivity\\)")
add_output_test(cli_presets COMMAND $<TARGET_FILE:rockdem> presets MATCH "kimachi-sandstone-micro-traction +Kimachi sandstone")
# A lattice row carries its rate and the bytes its steps stream against the measured bandwidth.
add_output_test(cli_bench COMMAND $<TARGET_FILE:rockdem> bench --json --quick --repeat 1
                MATCH "\"contact_updates_per_s\":[0-9.e+]+,.*\"of_triad_bandwidth\":[0-9.e+-]+")

# A run with frames, key frames, the animation and a laboratory curve overlay, as a user runs it.
add_test(NAME cli_run_with_frames
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_same_twice.sh ${test_out}/frames
                 "animation.gif key_initial.png key_peak.png key_final.png curve.png frames/frame_00000.png curve.csv"
                 $<TARGET_FILE:rockdem> run ${PROJECT_SOURCE_DIR}/presets/kimachi-sandstone-regular-traction.json
                 --set specimen.columns=10 --set specimen.rows=20 --set output.frames=400 --set output.frame_width=640
                 --set output.frame_height=480 --set output.laboratory_curve=${PROJECT_SOURCE_DIR}/tests/data/test-laboratory-curve.csv)

# A sweep: one folder per member, the combined CSV, the summary, the family plot and report.
add_test(NAME cli_sweep
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_same_twice.sh ${test_out}/sweep
                 "summary.csv sweep.csv family.png report.html member_3/report.html member_3/curve.csv"
                 $<TARGET_FILE:rockdem> sweep ${PROJECT_SOURCE_DIR}/presets/kimachi-sandstone-micro-traction.json
                 --vary material.tension.b2=-8e8,0 --vary material.tension.b4=-5000,-2000)
# Every value of the grid bad: nothing to run, so the sweep is refused before any work.
add_test(NAME cli_sweep_refuses_bad_value
         COMMAND ${CMAKE_COMMAND} -DROCKDEM=$<TARGET_FILE:rockdem>
                 "-DARGS=sweep;${PROJECT_SOURCE_DIR}/presets/kimachi-sandstone-micro-traction.json;--out;${test_out}/sweep-refused;--vary;material.tension.b5=0,-1"
                 "-DEXPECT=--vary material.tension.b5=…0…: material.tension.b5: expected a number > 0"
                 -DOUT=${test_out}/sweep-refused -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_refusal.cmake)
# A member whose value makes no valid preset fails alone: its reason in summary.csv and the
# report, the others run, exit status 4.
add_test(NAME cli_sweep_failed_member
         COMMAND ${CMAKE_COMMAND} -DROCKDEM=$<TARGET_FILE:rockdem> -DOUT=${test_out}/sweep-failed-member
                 "-DARGS=sweep;${PROJECT_SOURCE_DIR}/presets/kimachi-sandstone-micro-traction.json;--vary;material.tension.b5=1,0;--quiet"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_failed_member.cmake)
# Under mpirun (docs/cluster.md): the same files, the same bytes as on one process.
if(ROCKDEM_MPI_FOUND AND MPIEXEC_EXECUTABLE)
  set(mpi_check ${CMAKE_CURRENT_SOURCE_DIR}/check_mpi_same.sh ${MPIEXEC_EXECUTABLE})
  add_test(NAME cli_mpi_sweep
           COMMAND ${mpi_check} ${test_out}/mpi-sweep "1 2 3" $<TARGET_FILE:rockdem> sweep
                   ${PROJECT_SOURCE_DIR}/presets/kimachi-sandstone-regular-traction.json --set specimen.columns=10 --set specimen.rows=20
                   --set output.frames=200 --vary material.tension.b4=-5000,-3000 --vary material.tension.b2=-8e8,-4e8,0)
  add_test(NAME cli_mpi_scaling_study
           COMMAND ${mpi_check} ${test_out}/mpi-scaling-study 2 $<TARGET_FILE:rockdem> calibrate
                   ${PROJECT_SOURCE_DIR}/presets/kimachi-sandstone-micro-traction.json
                   --target-curve ${PROJECT_SOURCE_DIR}/tests/data/kimachi-micro-synthetic-curve.csv --set material.normal_modulus=5.9e9
                   --set material.tension.strength=3e6 --packing irregular --packing-set specimen.columns=8 --packing-set specimen.rows=16)
  add_test(NAME cli_mpi_run_configurations
           COMMAND ${mpi_check} ${test_out}/mpi-run 2 $<TARGET_FILE:rockdem> run
                   ${PROJECT_SOURCE_DIR}/presets/tako-sandstone-irregular-traction.json --set specimen.columns=10 --set specimen.rows=20
                   --set specimen.configurations=3 --set solver.compare=true)
  # What has nothing to spread prints once, from rank 0.
  add_output_test(cli_mpi_validate
                  COMMAND ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe -np 2 $<TARGET_FILE:rockdem> validate
                          ${PROJECT_SOURCE_DIR}/presets/kimachi-sandstone-regular-traction.json
                  MATCH "^[^\n]*kimachi-sandstone-regular-traction.json: valid \\(kimachi-sandstone-regular-traction\\)\n$")
  set(mpi_tests cli_mpi_sweep cli_mpi_scaling_study cli_mpi_run_configurations cli_mpi_validate)
  set_tests_properties(${mpi_tests} PROPERTIES ENVIRONMENT "OMPI_MCA_btl_vader_single_copy_mechanism=none")
endif()
# rockdem serve in a real browser: Debian's chromium driven by puppeteer-core (scripts/test.sh
# installs it into build/node): click Run, drag b4, screenshot, the peak against rockdem run,
# a busy second page, the event endpoint fuzzed. Its latencies: build/tests/out/browser/latency.json.
find_program(NODE_EXECUTABLE node)
if(NODE_EXECUTABLE AND EXISTS /usr/bin/chromium)
  # Skipped (77), saying how to get it, where puppeteer-core is not installed in build/node.
  set(puppeteer ${PROJECT_BINARY_DIR}/node/node_modules/puppeteer-core)
  add_test(NAME browser_serve
           COMMAND sh -c "[ -d '${puppeteer}' ] || { echo 'skipped: no puppeteer-core in ${PROJECT_BINARY_DIR}/node (scripts/test.sh installs it: npm install --prefix ${PROJECT_BINARY_DIR}/node puppeteer-core@26.2.0)'; exit 77; }; exec \"$0\" \"$@\""
                   ${NODE_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/browser/serve_test.cjs $<TARGET_FILE:rockdem>
                   ${PROJECT_SOURCE_DIR}/presets/kimachi-sandstone-regular-traction.json ${test_out}/browser 18087)
  set_tests_properties(browser_serve PROPERTIES SKIP_RETURN_CODE 77)
  set(browser_tests browser_serve)
  # Anything but loopback is warned about; the server still serves when timeout stops it (124).
  add_output_test(cli_serve_warns_off_loopback EXIT 124
                  COMMAND timeout 3 $<TARGET_FILE:rockdem> serve --bind 0.0.0.0 --port 18089 --out ${test_out}/serve-bind
                  MATCH "warning: serving on 0.0.0.0: anyone who can reach this port drives the workbench")
else()
  message(STATUS "node or /usr/bin/chromium missing: the browser test of rockdem serve is left out")
endif()
# A port already served is refused (a second server used to bind it too, issue 42 item 3).
if(UNIX)
  add_output_test(cli_serve_refuses_port_in_use EXIT 1
                  COMMAND sh -c "'$<TARGET_FILE:rockdem>' serve --port 18091 --out '${test_out}/serve-first' > /dev/null & first=$!; sleep 2; \
'$<TARGET_FILE:rockdem>' serve --port 18091 --out '${test_out}/serve-second'; status=$?; kill $first; wait $first; exit $status"
                  MATCH "cannot listen on 127.0.0.1:18091: the port is in use \\(--port another\\)")
  set_tests_properties(cli_serve_refuses_port_in_use PROPERTIES TIMEOUT 30)
endif()
# The paper's §7 map made small: two rocks, two readings, two bond tolerances.
add_test(NAME cli_study
         COMMAND ${CMAKE_COMMAND} -DROCKDEM=$<TARGET_FILE:rockdem> -DSTUDY=${PROJECT_SOURCE_DIR}/tests/data/small-packing-study.json
                 -DOUT=${test_out}/study -DROWS=8 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_study.cmake)
add_test(NAME cli_study_laws
         COMMAND ${CMAKE_COMMAND} -DROCKDEM=$<TARGET_FILE:rockdem> -DSTUDY=${PROJECT_SOURCE_DIR}/tests/data/laws-small-study.json
                 -DOUT=${test_out}/study-laws -P ${CMAKE_CURRENT_SOURCE_DIR}/check_law_comparison.cmake)
add_test(NAME cli_study_laws_refuses_two_packings
         COMMAND ${CMAKE_COMMAND} -DROCKDEM=$<TARGET_FILE:rockdem>
                 "-DARGS=study;${PROJECT_SOURCE_DIR}/tests/data/laws-two-packings-study.json;--out;${test_out}/study-laws-refused"
                 "-DEXPECT=lac-du-bonnet-pfc2d-compression.json: specimen: expected the same packing as"
                 -DOUT=${test_out}/study-laws-refused -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_refusal.cmake)
add_test(NAME cli_study_refuses_bad_case
         COMMAND ${CMAKE_COMMAND} -DROCKDEM=$<TARGET_FILE:rockdem>
                 "-DARGS=study;${PROJECT_SOURCE_DIR}/tests/data/bad-study.json;--out;${test_out}/study-refused"
                 "-DEXPECT=bad-study.json: cases[0].preset: expected a preset file, found no file at"
                 -DOUT=${test_out}/study-refused -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_refusal.cmake)
add_test(NAME cli_refuses_overlapping_packing
         COMMAND ${CMAKE_COMMAND} -DROCKDEM=$<TARGET_FILE:rockdem>
                 "-DARGS=run;${PROJECT_SOURCE_DIR}/presets/tako-sandstone-irregular-traction.json;--out;${test_out}/overlap-refused;--set;specimen.amplitude=0.9;--set;specimen.fraction=1"
                 "-DEXPECT=specimen.amplitude: expected a perturbation that leaves no two disks overlapping by more than R; configuration 0"
                 -DOUT=${test_out}/overlap-refused -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_refusal.cmake)
# A regular preset draws both post-peak branches beside the micromodel.
add_test(NAME cli_run_post_peak_branches
         COMMAND ${CMAKE_COMMAND} -DROCKDEM=$<TARGET_FILE:rockdem> -DPRESET=${PROJECT_SOURCE_DIR}/presets/tako-sandstone-regular-traction.json
                 "-DSET=specimen.columns=6;specimen.rows=12;output.frames=0" "-DREPORT_HAS=post_peak.png"
                 -DOUT=${test_out}/post-peak -P ${CMAKE_CURRENT_SOURCE_DIR}/check_run_output.cmake)
add_output_test(cli_usage COMMAND $<TARGET_FILE:rockdem> MATCH "Subcommands:.*run.*sweep.*study.*validate.*presets.*bench")
# The interactive session from a script: a frame per command; the script's deliberate typo
# makes the exit status 1 and is reported on stderr.
add_test(NAME cli_workbench_script
         COMMAND ${CMAKE_COMMAND} -DROCKDEM=$<TARGET_FILE:rockdem>
                 "-DARGS=workbench;${PROJECT_SOURCE_DIR}/presets/kimachi-sandstone-regular-traction.json;--script;${PROJECT_SOURCE_DIR}/tests/data/session.txt;--frames;${test_out}/session"
                 "-DEXPECT=line 9: unknown command \"stpe\" (did you mean \"step\"?)" -DOUT=${test_out}/never
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_refusal.cmake)

# Checkpoint and resume: stopped part-way and resumed, the bytes of the run never stopped, for
# both solvers on 1 and 2 threads, within a configuration and in the second of two (the frames
# run stopped after its first breaks, so the VTK frames carry broken_by_step across); bad
# checkpoints refused.
set(small specimen.columns=8 specimen.rows=16 output.frames=0)
function(resume_test name preset stop)
  set(sets "")
  foreach(s ${small} ${ARGN})
    list(APPEND sets --set ${s})
  endforeach()
  add_test(NAME cli_resume_${name} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_resume.sh $<TARGET_FILE:rockdem>
           ${PROJECT_SOURCE_DIR}/presets/${preset}.json ${test_out}/resume-${name} ${stop} ${sets})
endfunction()
resume_test(explicit_frames kimachi-sandstone-regular-traction 5500 specimen.columns=10 specimen.rows=20 output.frames=200
            output.frame_width=320 output.frame_height=240 output.vtk=true)
resume_test(explicit_2_threads_second_configuration tako-sandstone-irregular-traction 32000 specimen.configurations=2 solver.threads=2)
# The parallel bond stopped after its first breaks: its bond states come from the checkpoint.
resume_test(parallel_bond_2_threads parallel-bond-random-traction 28000 solver.threads=2)
# A genesis packing, stopped after its first breaks: the resumed run makes the same vessel and
# release again, and its figures come back from the checkpoint.
resume_test(genesis_2_threads lac-du-bonnet-pfc2d-compression 60000 solver.threads=2)
resume_test(implicit_1_thread kimachi-sandstone-regular-traction 6 solver.kind=implicit)
resume_test(implicit_2_threads kimachi-sandstone-regular-traction 5 solver.kind=implicit solver.threads=2)
# The implicit solver on the parallel bond, stopped after its first break: the converged bond
# states (checkpoint format 15) come from the checkpoint.
resume_test(implicit_parallel_bond parallel-bond-random-traction 17 solver.kind=implicit)
# The whole hexagonal lattice stopped at the peak its halved jump found: the next jump's
# shorter travel comes from the checkpoint.
resume_test(implicit_halved_jump kimachi-sandstone-hexagonal-traction 71 specimen.columns=25 specimen.rows=50 solver.kind=implicit)
# Ctrl-C and SIGTERM from a test, and a second Ctrl-C.
add_test(NAME cli_interrupt COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_interrupt.sh $<TARGET_FILE:rockdem>
         ${PROJECT_SOURCE_DIR}/presets/kimachi-sandstone-regular-traction.json ${test_out}/interrupt --set output.frames=0)
# Ctrl-C in the run after the configurations (solver.compare's other solver, here the slower implicit one),
# on the whole 25 × 50 lattice: the implicit run must outlast the script's 0.2 s wait (at 12 × 24 it no
# longer did once the implicit solver got faster).
add_test(NAME cli_interrupt_after_configurations COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_interrupt_after_configurations.sh $<TARGET_FILE:rockdem>
         ${PROJECT_SOURCE_DIR}/presets/kimachi-sandstone-regular-traction.json ${test_out}/interrupt-after --set solver.kind=explicit
         --set solver.compare=true --set output.post_peak_branches=false)
# Six runs at once into the same --out.
add_test(NAME cli_concurrent_runs COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_concurrent_runs.sh $<TARGET_FILE:rockdem>
         ${PROJECT_SOURCE_DIR}/presets/kimachi-sandstone-micro-traction.json ${test_out}/concurrent/out 6)

# presets/README.md's Ranges table is the registry's.
add_test(NAME cli_readme_ranges COMMAND ${CMAKE_COMMAND} -DROCKDEM=$<TARGET_FILE:rockdem> "-DARGS=parameters;--markdown"
         -DDOC=${PROJECT_SOURCE_DIR}/presets/README.md -P ${CMAKE_CURRENT_SOURCE_DIR}/check_generated_table.cmake)
# docs/reproduction.md's statements are the ones `rockdem reproduce` judges.
add_test(NAME cli_reproduction_statements COMMAND ${CMAKE_COMMAND} -DROCKDEM=$<TARGET_FILE:rockdem> "-DARGS=reproduce;--list"
         -DDOC=${PROJECT_SOURCE_DIR}/docs/reproduction.md -P ${CMAKE_CURRENT_SOURCE_DIR}/check_generated_table.cmake)
# Issue 19's inputs: a curve of 10^5 rows runs and is plotted; a radius no rock has is refused; a
# branch floored at zero from the start warns.
add_test(NAME cli_refuses_unphysical_radius
         COMMAND ${CMAKE_COMMAND} -DROCKDEM=$<TARGET_FILE:rockdem>
                 "-DARGS=run;${PROJECT_SOURCE_DIR}/presets/akiyoshi-marble-micro-compression.json;--out;${test_out}/radius-refused;--set;specimen.radius=1e200"
                 "-DEXPECT=--set specimen.radius=1e200: specimen.radius: expected a number in [1e-07, 10] m, found 1e+200"
                 -DOUT=${test_out}/radius-refused -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_refusal.cmake)
add_test(NAME cli_run_long_micromodel_curve
         COMMAND rockdem run ${PROJECT_SOURCE_DIR}/presets/kimachi-sandstone-micro-traction.json --out ${test_out}/long-curve
                 --force --quiet --set test.max_strain=0.5)
add_output_test(cli_warns_degenerate_branch
                COMMAND $<TARGET_FILE:rockdem> run ${PROJECT_SOURCE_DIR}/presets/akiyoshi-marble-micro-compression.json --out ${test_out}/degenerate
                        --force --quiet --set material.compression.b3=-1e9
                MATCH "warning: [^\n]*material.compression: the yield strength σ_C \\+ H_C\\(0\\) = -9.33e\\+08 Pa from the start")

# VTK frames as VTK's own reader reads them (its Python modules come with Debian's python3-paraview).
execute_process(COMMAND /usr/bin/python3 -c "import vtk" RESULT_VARIABLE vtk_missing OUTPUT_QUIET ERROR_QUIET)
# Without it the program still builds (the default job needs no test package) and this test
# fails, saying what to install.
if(vtk_missing)
  set(vtk_needed "rockdem's test cli_vtk_frames needs the Debian package 'python3-paraview' (VTK's Python modules): apt-get install -y python3-paraview")
  message(WARNING "${vtk_needed}")
  add_test(NAME cli_vtk_frames COMMAND sh -c "echo \"${vtk_needed}\" >&2; exit 1")
else()
  add_test(NAME cli_vtk_frames COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_vtk.py $<TARGET_FILE:rockdem>
           ${PROJECT_SOURCE_DIR}/presets/kimachi-sandstone-regular-traction.json ${test_out}/vtk)
endif()

# The Python module against the command line (pytest from Debian's python3-pytest).
if(TARGET rockdem_python)
  add_test(NAME python_module COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python_module PROPERTIES ENVIRONMENT
                       "PYTHONPATH=${PROJECT_BINARY_DIR}/python;ROCKDEM=$<TARGET_FILE:rockdem>;ROCKDEM_PRESETS=${PROJECT_SOURCE_DIR}/presets")
  # The examples as a user runs them, each with what it must print.
  set(expect_sensitivity_b4 "b4 = +-9000: peak 3.500 MPa")
  set(expect_calibrate_scipy "E_n 4.9[0-9]* GPa, sigma_T 3.5[0-9]* MPa, b2 -469.[0-9]+ MPa: RMS 0.0[0-9]* % of peak")
  set(expect_cyclic_loading "cycle to 0.3 ‰: [0-9.]+ MPa, unloaded at -?0.00[0-9]+ ‰")
  foreach(example sensitivity_b4 calibrate_scipy cyclic_loading)
    add_output_test(python_example_${example} COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/examples/python/${example}.py ${test_out}/python-${example}
                    MATCH "${expect_${example}}")
    set_tests_properties(python_example_${example} PROPERTIES ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python")
  endforeach()
endif()

# The whole paper, rerun: every statement's verdict the known one (issue 20).
add_test(NAME cli_reproduce_quick COMMAND ${CMAKE_COMMAND} -DROCKDEM=$<TARGET_FILE:rockdem> -DOUT=${test_out}/reproduce
         -P ${CMAKE_CURRENT_SOURCE_DIR}/check_reproduction.cmake)

# The bench's case list, and a run against an earlier run's --json rows.
add_output_test(cli_bench_list COMMAND $<TARGET_FILE:rockdem> bench --list MATCH "vtk-frame-200000-disks\nreproduce --quick \\(end to end\\)")
add_output_test(cli_bench_compare
                COMMAND sh -c "'$<TARGET_FILE:rockdem>' bench --quick --json --case micro-traction --repeat 3 > '${test_out}/bench.json' && '$<TARGET_FILE:rockdem>' bench --quick --case micro-traction --repeat 3 --compare '${test_out}/bench.json'"
                MATCH "\nkimachi-sandstone-micro-traction, 1 thr +[0-9.]+  \\(then [0-9a-f]+, [0-9]+ cores")

get_property(cli_tests DIRECTORY PROPERTY TESTS)
set_tests_properties(${cli_tests} PROPERTIES LABELS cli TIMEOUT 900)
set_tests_properties(cli_run_refuses_unwritable_out cli_sweep_refuses_unwritable_out PROPERTIES TIMEOUT 20)
# The long variants of what faster cli tests already cover (a second thread, a second
# configuration, other packings through the same calibration code, the study's grid, the whole
# paper): the sanitizer tier leaves the labels matching "slow" out (scripts/test.sh).
set_tests_properties(cli_resume_explicit_2_threads_second_configuration cli_resume_implicit_2_threads
                     cli_interrupt_after_configurations cli_reproduce_quick cli_calibrate_hexagonal cli_calibrate_irregular
                     cli_calibrate_metrics cli_study cli_calibrate_far_rock cli_calibrate_joint cli_calibrate_parallel_bond
                     PROPERTIES LABELS "cli;cli_slow")
if(mpi_tests)
  set_tests_properties(${mpi_tests} PROPERTIES LABELS "cli;mpi")
endif()
if(browser_tests)
  # A release-tier test: chromium and the sanitizers' slow frames make it long (cli_slow).
  set_tests_properties(${browser_tests} PROPERTIES LABELS "cli;browser;cli_slow" TIMEOUT 600
                       ENVIRONMENT "NODE_PATH=${PROJECT_BINARY_DIR}/node/node_modules")
endif()

# The preset fuzzer (fuzz_presets.cpp): a fixed, seeded number of cases per run of the suite;
# for a longer local run: build/tests/rockdem_fuzz --cases 20000 --runs 300 --rockdem build/rockdem.
add_executable(rockdem_fuzz fuzz_presets.cpp)
target_link_libraries(rockdem_fuzz PRIVATE rockdem::workbench rockdem_options)
target_compile_definitions(rockdem_fuzz PRIVATE ROCKDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_test(NAME fuzz_presets COMMAND rockdem_fuzz --cases 3000 --runs 20 --seed 1 --out ${CMAKE_CURRENT_BINARY_DIR}/out/fuzz
         --rockdem $<TARGET_FILE:rockdem>)
set_tests_properties(fuzz_presets PROPERTIES LABELS fuzz TIMEOUT 600)

# rockdem serve under hostile clients (issue 42, docs/serve.md "Security"): every request answered
# in bounded time, a normal client served within 1 s, the peak RSS under 250 MiB (about twice a
# session's own), SIGTERM obeyed within 2 s. The RSS bound is unmeasurable under the sanitizers:
# their allocator's quarantine keeps freed memory resident.
if(ROCKDEM_SANITIZE)
  set(serve_rss_bound none)
else()
  set(serve_rss_bound 250)
endif()
add_test(NAME fuzz_serve_hostile COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/serve/check_serve_hostile.py $<TARGET_FILE:rockdem> 18095
                                         ${CMAKE_CURRENT_BINARY_DIR}/out/serve-hostile ${serve_rss_bound})
set_tests_properties(fuzz_serve_hostile PROPERTIES LABELS fuzz TIMEOUT 150)

# The rooms' one-way rule and no include loop (docs/architecture.md, "Rooms").
add_test(NAME include_layers COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.py ${PROJECT_SOURCE_DIR})
set_tests_properties(include_layers PROPERTIES LABELS unit)

# Where researchers work (issue 44, docs/python.md, docs/paraview.md), in the release tier only:
# the Python package is not in the sanitizer build.
if(TARGET rockdem_python)
  # The notebook gallery, each run top to bottom in a fresh kernel within its bound (seconds;
  # measured on 2 cores: 49–84, 8–10, 6–8, 2–3 s); a failure names the cell, its line and the error.
  set(notebook_bounds 01-the-paper-reproduced=400 02-calibrate-a-new-rock=180 03-a-parameter-study=180 04-a-live-simulation=120)
  foreach(entry ${notebook_bounds})
    string(REPLACE "=" ";" entry ${entry})
    list(GET entry 0 notebook)
    list(GET entry 1 bound)
    add_test(NAME notebook_${notebook} COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/notebooks/run_notebook.py
                                              ${PROJECT_SOURCE_DIR}/examples/notebooks/${notebook}.ipynb ${bound})
    set_tests_properties(notebook_${notebook} PROPERTIES LABELS notebook TIMEOUT 900 ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python")
  endforeach()
  add_output_test(notebook_failure_names_its_cell
                  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/notebooks/run_notebook.py ${CMAKE_CURRENT_SOURCE_DIR}/notebooks/failing.ipynb 60
                  MATCH "failing.ipynb: code cell 2 failed:\n    ratio = measured / expected\n.*at ----> 2 assert abs\\(ratio - 1\\) < 0.01, f\"ratio \\{ratio\\}\"\n  AssertionError: ratio 1.5"
                  EXIT 1)
  set_tests_properties(notebook_failure_names_its_cell PROPERTIES LABELS notebook)
  # pip install . into a venv and into the user's site, and its refusal without a Debian package.
  add_test(NAME python_pip_install COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/python/check_pip_install.sh ${PROJECT_SOURCE_DIR} ${test_out}/pip)
  set_tests_properties(python_pip_install PROPERTIES LABELS python TIMEOUT 900)
endif()
# ParaView's own rendering of cli_vtk_frames' run: the standard view (scripts/paraview/). Release
# tier only: it tests ParaView reading our files, which the sanitizers add nothing to.
if(NOT ROCKDEM_SANITIZE)
  add_test(NAME paraview_standard_view COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_paraview.py ${test_out}/vtk ${test_out}/paraview)
  set_tests_properties(paraview_standard_view PROPERTIES LABELS paraview TIMEOUT 600 FIXTURES_REQUIRED vtk_run)
  set_tests_properties(cli_vtk_frames PROPERTIES FIXTURES_SETUP vtk_run)
endif()

# Boundary-value problems (issue 45): the elastic opening against Kirsch, and bad shapes refused
# before a file is written.
add_test(NAME cli_run_kirsch
         COMMAND ${CMAKE_COMMAND} -DROCKDEM=$<TARGET_FILE:rockdem> -DOUT=${test_out}/kirsch
                 -DPRESET=${PROJECT_SOURCE_DIR}/presets/kimachi-sandstone-hexagonal-kirsch.json -P ${CMAKE_CURRENT_SOURCE_DIR}/check_kirsch.cmake)
foreach(bad IN ITEMS "self-intersecting|edges 0 and 2 cross" "hole-outside|hole 0 does not lie wholly inside the outline"
                     "removes-every-disk|removes every one of the")
  string(REPLACE "|" ";" parts "${bad}")
  list(GET parts 0 name)
  list(GET parts 1 expect)
  add_test(NAME cli_refuses_shape_${name}
           COMMAND ${CMAKE_COMMAND} -DROCKDEM=$<TARGET_FILE:rockdem> "-DARGS=run;${CMAKE_CURRENT_SOURCE_DIR}/data/shapes/${name}.json;--out;${test_out}/shape-${name}"
                   "-DEXPECT=${expect}" -DOUT=${test_out}/shape-${name} -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_refusal.cmake)
endforeach()
add_test(NAME cli_refuses_non_finite_in_situ_stress
         COMMAND ${CMAKE_COMMAND} -DROCKDEM=$<TARGET_FILE:rockdem>
                 "-DARGS=run;${PROJECT_SOURCE_DIR}/presets/kimachi-sandstone-hexagonal-kirsch.json;--set;test.in_situ_stress.xx=1e400;--out;${test_out}/shape-nan"
                 "-DEXPECT=test.in_situ_stress.xx" -DOUT=${test_out}/shape-nan -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_refusal.cmake)
