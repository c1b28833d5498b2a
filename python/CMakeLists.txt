# The Python package `rockdem` for Debian's /usr/bin/python3 (not whatever python3 is first on
# PATH), laid out in build/python/rockdem/ as it is installed: the package's Python files
# (links to python/rockdem/), the compiled half _rockdem*.so, and bin/rockdem (a link to the
# program, for `python3 -m rockdem`). PYTHONPATH=build/python imports it from the build;
# `pip install .` (pyproject.toml) installs a copy.
# Not in the sanitizer build: an ASan module cannot load into an uninstrumented Python.
if(ROCKDEM_SANITIZE)
  return()
endif()
# Cached: pip's build (python/packaging/rockdem_build.py) reuses a build for the Python it installs into.
set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the package is built for")
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 CONFIG QUIET)
rockdem_require(pybind11_FOUND "pybind11-dev python3-dev")
set(package ${PROJECT_BINARY_DIR}/python/rockdem)
# NO_EXTRAS: no link-time optimisation (its serial LTRANS note would be the build's one warning).
pybind11_add_module(rockdem_python NO_EXTRAS module.cpp)
set_target_properties(rockdem_python PROPERTIES OUTPUT_NAME _rockdem LIBRARY_OUTPUT_DIRECTORY ${package})
target_link_libraries(rockdem_python PRIVATE rockdem::studies rockdem_options)
file(MAKE_DIRECTORY ${package}/bin)
file(GLOB package_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/rockdem/*.py)
foreach(source ${package_sources})
  get_filename_component(name ${source} NAME)
  file(CREATE_LINK ${source} ${package}/${name} SYMBOLIC)
endforeach()
file(CREATE_LINK ${PROJECT_BINARY_DIR}/rockdem ${package}/bin/rockdem SYMBOLIC)
