# A project outside uwbsim's tree, built against an installed uwbsim (tests/install/install_test.sh):
# cmake -S . -B build -DCMAKE_PREFIX_PATH=<prefix>. The same lines as README.md's example.
cmake_minimum_required(VERSION 3.22)
project(uwbsim_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(uwbsim REQUIRED)
add_executable(consumer main.cc)
target_link_libraries(consumer PRIVATE uwb::localization uwb::model)
