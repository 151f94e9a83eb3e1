# uwb::renders: off-screen frames (OSMesa, PRIVATE), video/PNG output, gnuplot figures. Depends on core only.
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)

add_library(uwb_renders
  coverage_plots.cc
  frame_renderer.cc
  gl_frame_renderer.cc
  internal/frame_layout.cc
  internal/gl_text.cc
  internal/gnuplot.cc
  internal/subprocess.cc
  playback.cc
  plots.cc
  render_inputs.cc
  sweep_plots.cc
  video_output.cc
)
add_library(uwb::renders ALIAS uwb_renders)
uwb_setup_library(uwb_renders)  # includes, PIC, export as uwb::renders, install (cmake/uwb_install.cmake)
target_link_libraries(uwb_renders
  PUBLIC uwb::core
  PRIVATE PkgConfig::OSMESA PkgConfig::STB)
