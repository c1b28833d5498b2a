include(doctest)
add_executable(rockdem_tests
  main_test.cpp
  contact_law_test.cpp
  micromodel_test.cpp
  scenario_test.cpp
)
target_link_libraries(rockdem_tests PRIVATE rockdem::workbench doctest::doctest rockdem_options)
target_compile_definitions(rockdem_tests PRIVATE ROCKDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
doctest_discover_tests(rockdem_tests)
