# The DEM core: no rendering, no JSON, no files.
add_library(rockdem_sim
  contact_law.cpp
  curve_metrics.cpp
  micromodel.cpp
)
add_library(rockdem::sim ALIAS rockdem_sim)
target_include_directories(rockdem_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(rockdem_sim PRIVATE rockdem_options)
