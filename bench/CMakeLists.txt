# Generator throughput (issue 2): build/bench/generate/generate_bench.
add_subdirectory(generate)

# Channel calibration against eWINE (issue 3): bench/calibration/run.sh.
add_subdirectory(calibration)
add_subdirectory(model)
add_subdirectory(localization)
