# Classifier benchmark (issue 4): C++ side of bench/model/run.sh.
add_executable(model_bench model_bench.cc)
target_link_libraries(model_bench PRIVATE uwb::model Threads::Threads)
