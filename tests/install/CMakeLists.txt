# uwbsim as an installed CMake package (install_test.sh says what it checks): install into a temporary
# prefix, a consumer project with find_package(uwbsim), the installed uwbsim finding the installed scenes.
# The whole suite's build must be complete (cmake --install needs every installed file).
add_test(NAME install_package
         COMMAND sh "${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh" "${CMAKE_BINARY_DIR}" "${UWB_SOURCE_DIR}"
                 "${CMAKE_CURRENT_BINARY_DIR}/work" "${CMAKE_CXX_COMPILER}" "${CMAKE_CXX_COMPILER_LAUNCHER}")
set_tests_properties(install_package PROPERTIES TIMEOUT 300)
