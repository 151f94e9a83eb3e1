# uwb::model: features, the MLP, training, metrics, model files and the ONNX export. Depends on uwb::core
# (+ libonnx_proto and libprotobuf PRIVATE).
add_library(uwb_model
  classifier.cc
  features.cc
  internal/dense_kernels.cc
  internal/thread_pool.cc
  metrics.cc
  mlp.cc
  onnx_export.cc
  standardizer.cc
  sweep.cc
  trainer.cc
)
add_library(uwb::model ALIAS uwb_model)
uwb_setup_library(uwb_model)  # includes, PIC, export as uwb::model, install (cmake/uwb_install.cmake)
# ONNX's own protobuf messages (Debian's libonnx-dev: onnx/onnx-ml.pb.h and libonnx_proto) for onnx_export.cc;
# its CMake package links protobuf::libprotobuf, which FindProtobuf defines (libprotobuf-dev).
find_package(Protobuf REQUIRED)
find_package(ONNX REQUIRED)
target_link_libraries(uwb_model PUBLIC uwb::core PRIVATE Threads::Threads onnx_proto)
target_compile_options(uwb_model PRIVATE -O3)
# The GEMM kernels, and only they, can be built for the build machine with -DUWB_NATIVE=ON (-march=native).
# Off by default: shards run on other hosts must merge to the same bytes, and a -march=native binary gives
# other float results (FMA contraction, AVX-512 reduction order) and may not even start on an older CPU.
# bench/README.md ("-march=native") says what it gains. Their Eigen is renamed inside
# internal/dense_kernels.cc, so no AVX-512 Eigen symbol can be mixed with the rest of the program.
# -fno-math-errno lets GCC vectorize sqrt in the Adam update (we never read errno).
# -Wno-maybe-uninitialized: GCC 12 false positive inside its own avx512fintrin.h (GCC bug 105593).
set(uwb_kernel_options "-fno-math-errno")
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  list(APPEND uwb_kernel_options "-Wno-maybe-uninitialized")  # clang (the fuzz build) has no such warning
endif()
if(UWB_NATIVE)
  list(PREPEND uwb_kernel_options "-march=native")
endif()
set_source_files_properties(internal/dense_kernels.cc PROPERTIES COMPILE_OPTIONS "${uwb_kernel_options}")
