# Programs that use sim/ as a library, built and run by ctest.
add_executable(small_packing small_packing.cpp)
target_link_libraries(small_packing PRIVATE rockdem::sim rockdem_options)
if(ROCKDEM_TESTS)
  add_test(NAME example_small_packing COMMAND small_packing)
  set_tests_properties(example_small_packing PROPERTIES LABELS physics TIMEOUT 300
                       PASS_REGULAR_EXPRESSION "200 disks, 370 bonds")
endif()
