# uwb::model: features, the MLP, training, metrics and model files. Depends on uwb::core only.
add_library(uwb_model
  classifier.cc
  features.cc
  internal/dense_kernels.cc
  internal/thread_pool.cc
  metrics.cc
  mlp.cc
  standardizer.cc
  sweep.cc
  trainer.cc
)
add_library(uwb::model ALIAS uwb_model)
target_include_directories(uwb_model PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(uwb_model PUBLIC uwb::core PRIVATE Threads::Threads)
target_compile_options(uwb_model PRIVATE -O3)
# Only the GEMM kernels are built for this machine (the build machine is the run machine). Their Eigen is
# renamed inside internal/dense_kernels.cc, so no AVX-512 Eigen symbol can be mixed with the rest of the program.
# -fno-math-errno lets GCC vectorize sqrt in the Adam update (we never read errno).
# -Wno-maybe-uninitialized: GCC 12 false positive inside its own avx512fintrin.h (GCC bug 105593).
set_source_files_properties(internal/dense_kernels.cc PROPERTIES COMPILE_OPTIONS
  "-march=native;-fno-math-errno;-Wno-maybe-uninitialized")
