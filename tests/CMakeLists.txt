# A small library shared by the test binaries: paths to the repo and to ../shared/data.
add_library(uwb_testing STATIC testing/testing.cc)
add_library(uwb::testing ALIAS uwb_testing)
target_include_directories(uwb_testing PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/..")
target_compile_definitions(uwb_testing PRIVATE UWB_SOURCE_DIR="${UWB_SOURCE_DIR}")
target_link_libraries(uwb_testing PUBLIC GTest::gtest)

add_subdirectory(core)
add_subdirectory(io)
add_subdirectory(sim)
add_subdirectory(model)
add_subdirectory(localization)
add_subdirectory(renders)
add_subdirectory(pipeline)
add_subdirectory(apps)
add_subdirectory(sharding)
add_subdirectory(mcap_js)
# The folder of the onnx_model fixture (tests/onnx), which tests/onnx_js reads too.
set(UWB_ONNX_FIXTURE_DIR "${CMAKE_CURRENT_BINARY_DIR}/onnx/fixture")
add_subdirectory(onnx)
add_subdirectory(onnx_js)
add_subdirectory(ros2)
if(TARGET uwbsim_python)
  add_subdirectory(python)
endif()
# Not under the sanitizers: the installed static libraries would need the consumer linked with them too.
if(NOT UWB_SANITIZE)
  add_subdirectory(install)
endif()

# The include arrows between modules (STYLE.md's layering), checked on this tree, and the checker itself
# checked on fixture trees that break each rule (so a checker that always passes would fail here).
add_test(NAME layering_check COMMAND python3 "${UWB_SOURCE_DIR}/tools/check_layers.py" "${UWB_SOURCE_DIR}")
add_test(NAME layering_check_fixtures
         COMMAND python3 "${CMAKE_CURRENT_SOURCE_DIR}/layering/check_layers_test.py" "${UWB_SOURCE_DIR}/tools/check_layers.py")
