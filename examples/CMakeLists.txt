# Programs that use sim/ as a library, built and run by ctest.
add_executable(small_packing small_packing.cpp)
target_link_libraries(small_packing PRIVATE rockdem::sim rockdem_options)
if(ROCKDEM_TESTS)
  add_test(NAME example_small_packing COMMAND ${CMAKE_COMMAND} -DCOMMAND=$<TARGET_FILE:small_packing> "-DMATCH=200 disks, 370 bonds"
                                         -P ${PROJECT_SOURCE_DIR}/tests/expect_output.cmake)
  set_tests_properties(example_small_packing PROPERTIES LABELS physics TIMEOUT 300)
endif()
