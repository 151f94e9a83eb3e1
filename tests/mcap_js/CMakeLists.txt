# The real-client harness (README.md here) checked on itself: bags written by write_bag.mjs from a uwbsim run
# and read back by check_bag.mjs under Node.js, with the npm packages that setup.sh installs into the build
# tree. Without Node.js, npm or the npm registry the test fails, saying which: it is never skipped.
add_test(NAME mcap_js_self_test
         COMMAND sh "${CMAKE_CURRENT_SOURCE_DIR}/self_test.sh" "${CMAKE_BINARY_DIR}/apps/uwbsim"
                 "${CMAKE_CURRENT_BINARY_DIR}/node" "${CMAKE_CURRENT_BINARY_DIR}/self_test")
# uwbsim's own bags through the same clients, both ways (uwbsim_bags_test.sh says what it checks).
add_test(NAME mcap_js_uwbsim_bags
         COMMAND sh "${CMAKE_CURRENT_SOURCE_DIR}/uwbsim_bags_test.sh" "${CMAKE_BINARY_DIR}/apps/uwbsim"
                 "${CMAKE_CURRENT_BINARY_DIR}/node" "${CMAKE_CURRENT_BINARY_DIR}/uwbsim_bags")
# `uwbsim bag-info` on every layout @mcap/core's writer produces (bag_info_layouts_test.sh says what it checks).
add_test(NAME mcap_js_bag_info_layouts
         COMMAND sh "${CMAKE_CURRENT_SOURCE_DIR}/bag_info_layouts_test.sh" "${CMAKE_BINARY_DIR}/apps/uwbsim"
                 "${CMAKE_CURRENT_BINARY_DIR}/node" "${CMAKE_CURRENT_BINARY_DIR}/bag_info_layouts")
# They install into the same node folder: one at a time.
set_tests_properties(mcap_js_self_test mcap_js_uwbsim_bags mcap_js_bag_info_layouts PROPERTIES RESOURCE_LOCK mcap_js_node)
# The bag's message definitions through ROS 2's own IDL parser (rosidl_test.sh says what it checks).
add_test(NAME mcap_js_rosidl_definitions
         COMMAND sh "${CMAKE_CURRENT_SOURCE_DIR}/rosidl_test.sh" "${CMAKE_BINARY_DIR}/apps/uwbsim"
                 "${CMAKE_CURRENT_BINARY_DIR}/node" "${CMAKE_CURRENT_BINARY_DIR}/rosidl")
set_tests_properties(mcap_js_rosidl_definitions PROPERTIES RESOURCE_LOCK mcap_js_node)
