cmake_minimum_required(VERSION 3.25)
project(rockdem VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ROCKDEM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ROCKDEM_TESTS "Build the tests" ${PROJECT_IS_TOP_LEVEL})

# Every dependency is a Debian package; a missing one stops the configure step by name.
function(rockdem_require found package)
  if(NOT ${found})
    message(FATAL_ERROR "rockdem needs the Debian package '${package}': apt-get install -y ${package}")
  endif()
endfunction()

find_package(PkgConfig QUIET)
rockdem_require(PKG_CONFIG_FOUND pkg-config)
find_package(nlohmann_json 3.11 QUIET)
rockdem_require(nlohmann_json_FOUND nlohmann-json3-dev)
find_package(CLI11 QUIET)
rockdem_require(CLI11_FOUND libcli11-dev)
if(ROCKDEM_TESTS)
  find_package(doctest QUIET)
  rockdem_require(doctest_FOUND doctest-dev)
endif()

# Floating-point sums in a fixed order and no fused contractions: same bytes everywhere.
add_library(rockdem_options INTERFACE)
target_compile_options(rockdem_options INTERFACE -Wall -Wextra -Wpedantic -ffp-contract=off)
if(ROCKDEM_SANITIZE)
  target_compile_options(rockdem_options INTERFACE -fsanitize=address,undefined -fno-sanitize-recover=all
                                                   -fno-omit-frame-pointer)
  target_link_options(rockdem_options INTERFACE -fsanitize=address,undefined)
endif()

execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                OUTPUT_VARIABLE ROCKDEM_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT ROCKDEM_GIT_COMMIT)
  set(ROCKDEM_GIT_COMMIT unknown)
endif()

add_subdirectory(sim)
add_subdirectory(workbench)
if(ROCKDEM_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
