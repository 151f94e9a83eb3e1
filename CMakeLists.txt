cmake_minimum_required(VERSION 3.22)
project(uwbsim VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(UWB_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(UWB_BUILD_TESTS "Build the GoogleTest suites" ON)
option(UWB_BUILD_BENCH "Build the benchmarks in bench/" ON)
# The Python module (python/, pybind11). Off in the sanitizer and fuzz builds: an instrumented module would
# need the sanitizer runtime preloaded into the interpreter.
option(UWB_BUILD_PYTHON "Build the Python module in python/ (needs pybind11-dev and python3-dev)" ON)
# Off: the same bytes on every x86-64 host (shards built elsewhere merge exactly). On: the MLP kernels use
# -march=native (model/CMakeLists.txt); bench/README.md says what that gains.
# The libFuzzer targets of tests/fuzz (clang only): tests/fuzz/run.sh configures build-fuzz with it, and
# builds just those targets and the libraries they link.
option(UWB_FUZZ "Build the libFuzzer targets in tests/fuzz (needs clang)" OFF)
option(UWB_NATIVE "Build the MLP kernels with -march=native (results then depend on the build CPU)" OFF)

add_compile_options(-Wall -Wextra)
if(UWB_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

if(UWB_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "UWB_FUZZ=ON needs clang: -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # Coverage for libFuzzer in every library; the targets add the fuzzer's main (tests/fuzz/CMakeLists.txt).
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)

# Repository root, so tools can find scenes/, robots/ and ../shared/data at run time.
set(UWB_SOURCE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
# uwb_setup_library() for each library, uwb_install_package() below: `cmake --install` gives a CMake package.
include(cmake/uwb_install.cmake)

add_subdirectory(core)
add_subdirectory(io)
add_subdirectory(sim)
add_subdirectory(model)
add_subdirectory(localization)
add_subdirectory(renders)
add_subdirectory(pipeline)
add_subdirectory(apps)
uwb_install_package()
if(UWB_BUILD_PYTHON AND NOT UWB_SANITIZE AND NOT UWB_FUZZ)
  add_subdirectory(python)
endif()

if(UWB_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  # uwb_add_test(NAME <name> SOURCES <files...> LIBS <targets...>)
  # One helper for every test binary; each links its own module plus uwb::testing.
  function(uwb_add_test)
    cmake_parse_arguments(T "" "NAME" "SOURCES;LIBS" ${ARGN})
    add_executable(${T_NAME} ${T_SOURCES})
    target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} uwb::testing GTest::gtest GTest::gtest_main)
    gtest_discover_tests(${T_NAME} WORKING_DIRECTORY "${UWB_SOURCE_DIR}" DISCOVERY_TIMEOUT 60 NO_PRETTY_VALUES
                         PROPERTIES ENVIRONMENT "UWB_SOURCE_DIR=${UWB_SOURCE_DIR}"
                                    ENVIRONMENT_MODIFICATION "UWBSIM_BIN=set:${CMAKE_BINARY_DIR}/apps/uwbsim")
  endfunction()
  add_subdirectory(tests)
endif()

if(UWB_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

if(UWB_BUILD_BENCH)
  add_subdirectory(bench)
endif()
