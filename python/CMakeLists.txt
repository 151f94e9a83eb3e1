# The Python module `uwbsim` (python/README.md): pybind11 bindings over uwb::pipeline, built into
# <build>/python/uwbsim beside its pure-Python part, so `PYTHONPATH=<build>/python python3 -c 'import uwbsim'`
# works straight from the build. Debian's pybind11-dev and python3-dev; /usr/bin/python3 unless
# Python3_EXECUTABLE says otherwise (a pyenv python first on PATH has none of Debian's modules).
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.10 CONFIG REQUIRED)

set(uwb_python_dir "${CMAKE_BINARY_DIR}/python/uwbsim")
pybind11_add_module(uwbsim_python module.cc)
set_target_properties(uwbsim_python PROPERTIES OUTPUT_NAME _uwbsim LIBRARY_OUTPUT_DIRECTORY "${uwb_python_dir}")
target_link_libraries(uwbsim_python PRIVATE uwb::pipeline)
configure_file(uwbsim/__init__.py "${uwb_python_dir}/__init__.py" COPYONLY)
# The interpreter the module is built for, for tests/python.
set(UWB_PYTHON_EXECUTABLE "${Python3_EXECUTABLE}" CACHE INTERNAL "Python the module is built for")
