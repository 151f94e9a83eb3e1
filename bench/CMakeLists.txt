# Generator throughput (issue 2): build/bench/generate/generate_bench.
add_subdirectory(generate)

# Channel calibration against eWINE (issue 3): bench/calibration/run.sh.
add_subdirectory(calibration)
add_subdirectory(model)
add_subdirectory(localization)

# Renders frame rate (issue 6): build/bench/renders/render_bench; bench/renders/run.sh.
add_subdirectory(renders)
