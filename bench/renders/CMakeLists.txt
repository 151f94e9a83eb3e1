# Frame throughput of uwb::renders (issue 6): build/bench/renders/render_bench; end to end via run.sh.
add_executable(render_bench render_bench.cc)
target_link_libraries(render_bench PRIVATE uwb::renders)
