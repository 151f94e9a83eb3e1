# Localization speed and agreement vs SciPy (issue 5): bench/localization/run.sh.
add_executable(localization_bench localization_bench.cc)
target_link_libraries(localization_bench PRIVATE uwb::localization)
