add_executable(generate_bench generate_bench.cc)
target_link_libraries(generate_bench PRIVATE uwb::pipeline uwb::io uwb::sim uwb::core)
