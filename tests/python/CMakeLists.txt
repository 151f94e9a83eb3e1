# The Python module's tests (pytest, Debian's python3-pytest), with the module from this build
# (PYTHONPATH=<build>/python) and the build's uwbsim for the side-by-side checks; and the pip install of
# the package into a fresh venv.
add_test(NAME python_module_pytest
         COMMAND "${UWB_PYTHON_EXECUTABLE}" -m pytest -q -p no:cacheprovider "${CMAKE_CURRENT_SOURCE_DIR}")
set_tests_properties(python_module_pytest PROPERTIES
  ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;UWBSIM_BIN=$<TARGET_FILE:uwbsim>;PYTHONDONTWRITEBYTECODE=1")
add_test(NAME python_pip_install
         COMMAND sh "${CMAKE_CURRENT_SOURCE_DIR}/pip_install_test.sh" "${UWB_PYTHON_EXECUTABLE}" "${UWB_SOURCE_DIR}"
                 "${CMAKE_BINARY_DIR}")
# The example script, short: it must train both models, score them on eWINE and write its plot.
add_test(NAME python_example_train_on_synthetic
         COMMAND sh "${CMAKE_CURRENT_SOURCE_DIR}/example_test.sh" "${UWB_PYTHON_EXECUTABLE}" "${UWB_SOURCE_DIR}"
                 "${CMAKE_BINARY_DIR}")
