# The Python module `rockdem` for Debian's /usr/bin/python3 (not whatever python3 is first on
# PATH): build/python/rockdem*.so, imported with PYTHONPATH=build/python.
# Not in the sanitizer build: an ASan module cannot load into an uninstrumented Python.
if(ROCKDEM_SANITIZE)
  return()
endif()
set(Python_EXECUTABLE /usr/bin/python3)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 CONFIG QUIET)
rockdem_require(pybind11_FOUND "pybind11-dev python3-dev")
# NO_EXTRAS: no link-time optimisation (its serial LTRANS note would be the build's one warning).
pybind11_add_module(rockdem_python NO_EXTRAS module.cpp)
set_target_properties(rockdem_python PROPERTIES OUTPUT_NAME rockdem LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
target_link_libraries(rockdem_python PRIVATE rockdem::studies rockdem_options)
