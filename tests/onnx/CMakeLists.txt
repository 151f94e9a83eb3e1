# The ONNX export checked outside uwbsim. fixture.sh (the fixture onnx_model) trains a model on a synthetic
# run, exports it and classifies a second run with --with-features; check_onnx.py checks the graph with
# Debian's python3-onnx (onnx.checker, and a numpy evaluation of its own initializers against `classify`);
# tests/onnx_js runs it with ONNX Runtime. None loads uwbsim's libraries, so all run under the sanitizer build.
add_test(NAME onnx_fixture
         COMMAND sh "${CMAKE_CURRENT_SOURCE_DIR}/fixture.sh" "${CMAKE_BINARY_DIR}/apps/uwbsim" "${UWB_ONNX_FIXTURE_DIR}")
set_tests_properties(onnx_fixture PROPERTIES FIXTURES_SETUP onnx_model)
add_test(NAME onnx_python_check
         COMMAND /usr/bin/python3 "${CMAKE_CURRENT_SOURCE_DIR}/check_onnx.py" "${UWB_ONNX_FIXTURE_DIR}")
set_tests_properties(onnx_python_check PROPERTIES FIXTURES_REQUIRED onnx_model)
