add_executable(generate_bench generate_bench.cc)
target_link_libraries(generate_bench PRIVATE uwb::sim uwb::core)
