# The ONNX export run by the real runtime: ONNX Runtime's Node.js binding (onnxruntime-node, pinned in
# package.json and package-lock.json, installed by setup.sh into the build tree) on the rows of the
# onnx_model fixture (tests/onnx). Without Node.js, npm or the npm registry it fails, saying which: it is
# never skipped. Node loads only ONNX Runtime's addon, none of uwbsim's libraries.
add_test(NAME onnx_js_runtime
         COMMAND sh "${CMAKE_CURRENT_SOURCE_DIR}/ort_test.sh" "${CMAKE_CURRENT_BINARY_DIR}/node"
                 "${UWB_ONNX_FIXTURE_DIR}")
set_tests_properties(onnx_js_runtime PROPERTIES FIXTURES_REQUIRED onnx_model)
