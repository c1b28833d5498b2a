cmake_minimum_required(VERSION 3.25)
project(rockdem VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)  # the libraries link into the Python module too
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
find_package(Eigen3 3.4 QUIET NO_MODULE)
rockdem_require(Eigen3_FOUND libeigen3-dev)
find_package(box2d 2.4 QUIET)
rockdem_require(box2d_FOUND libbox2d-dev)
pkg_check_modules(IMGUI QUIET IMPORTED_TARGET imgui)
rockdem_require(IMGUI_FOUND libimgui-dev)
pkg_check_modules(OSMESA QUIET IMPORTED_TARGET osmesa)
rockdem_require(OSMESA_FOUND libosmesa6-dev)
pkg_check_modules(STB QUIET IMPORTED_TARGET stb)
rockdem_require(STB_FOUND libstb-dev)
pkg_check_modules(MICROHTTPD QUIET IMPORTED_TARGET libmicrohttpd)
rockdem_require(MICROHTTPD_FOUND libmicrohttpd-dev)
find_package(GIF QUIET)
rockdem_require(GIF_FOUND libgif-dev)
find_package(ZLIB QUIET)
rockdem_require(ZLIB_FOUND zlib1g-dev)
find_package(JPEG QUIET)
rockdem_require(JPEG_FOUND libjpeg-dev)
pkg_check_modules(NLOPT QUIET IMPORTED_TARGET nlopt_cxx>=2.7)
rockdem_require(NLOPT_FOUND libnlopt-cxx-dev)
# SuiteSparse's UMFPACK, the implicit solver's sparse LU (through <Eigen/UmfPackSupport>):
# Debian 12 ships no CMake or pkg-config file for it.
find_path(UMFPACK_INCLUDE_DIR umfpack.h PATH_SUFFIXES suitesparse)
find_library(UMFPACK_LIBRARY umfpack)
rockdem_require(UMFPACK_INCLUDE_DIR libsuitesparse-dev)
rockdem_require(UMFPACK_LIBRARY libsuitesparse-dev)
add_library(rockdem_umfpack INTERFACE)
target_include_directories(rockdem_umfpack SYSTEM INTERFACE ${UMFPACK_INCLUDE_DIR})
target_link_libraries(rockdem_umfpack INTERFACE ${UMFPACK_LIBRARY})
if(NOT EXISTS /usr/share/fonts/truetype/dejavu/DejaVuSans.ttf)
  message(FATAL_ERROR "rockdem needs the Debian package 'fonts-dejavu-core': apt-get install -y fonts-dejavu-core")
endif()
if(NOT EXISTS /usr/share/doc/libimgui-dev/examples/backends/imgui_impl_opengl3.cpp)
  message(FATAL_ERROR "rockdem needs the Debian package 'libimgui-dev' with its examples (the OpenGL3 backend source)")
endif()
# Optional: without MPI the program runs every task in one process (and says so in --version).
set(ROCKDEM_MPI_FOUND OFF)
if(NOT ROCKDEM_SANITIZE)
  find_package(MPI QUIET COMPONENTS CXX)
  set(ROCKDEM_MPI_FOUND ${MPI_CXX_FOUND})
endif()
if(NOT ROCKDEM_MPI_FOUND AND NOT ROCKDEM_SANITIZE)
  message(STATUS "MPI not found (Debian: libopenmpi-dev): rockdem runs every task in one process")
endif()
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
  # The DEM core's invariant checks (sim/support/checks.h): contact indices, finite forces, damage.
  target_compile_definitions(rockdem_options INTERFACE ROCKDEM_CHECKS)
endif()

execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                OUTPUT_VARIABLE ROCKDEM_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT ROCKDEM_GIT_COMMIT)
  set(ROCKDEM_GIT_COMMIT unknown)
endif()
# A commit moves HEAD's branch: configure again then, so that the bench's rows and the reports
# name the commit built, not the one first configured.
execute_process(COMMAND git rev-parse --absolute-git-dir WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                OUTPUT_VARIABLE rockdem_git_dir OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
execute_process(COMMAND git symbolic-ref -q HEAD WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                OUTPUT_VARIABLE rockdem_git_branch OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
foreach(head_file HEAD ${rockdem_git_branch} packed-refs)
  if(rockdem_git_dir AND EXISTS ${rockdem_git_dir}/${head_file})
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${rockdem_git_dir}/${head_file})
  endif()
endforeach()

# A library's include root: a folder in the build tree holding only a link to the library's
# sources, so that its headers are found as "<path>/x.h" by what links it, and by nothing else
# (the source tree's root is no include directory: an include of a room that is not linked
# fails to compile; docs/architecture.md, "Rooms").
function(rockdem_include_root target path)
  string(REPLACE "/" "-" root_name ${path})
  set(root ${PROJECT_BINARY_DIR}/include-roots/${root_name})
  get_filename_component(parent ${root}/${path} DIRECTORY)
  file(MAKE_DIRECTORY ${parent})
  file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${path} ${root}/${path} SYMBOLIC)
  target_include_directories(${target} PUBLIC ${root})
endfunction()

if(ROCKDEM_TESTS)
  enable_testing()
endif()
add_subdirectory(sim)
add_subdirectory(render)
add_subdirectory(workbench)
add_subdirectory(python)
add_subdirectory(examples)
if(ROCKDEM_TESTS)
  add_subdirectory(tests)
endif()
