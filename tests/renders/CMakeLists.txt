uwb_add_test(NAME renders_tests
  SOURCES
    frame_layout_test.cc
    frame_renderer_test.cc
    playback_test.cc
    plots_test.cc
    render_cli_test.cc
    render_inputs_test.cc
    video_output_test.cc
  LIBS uwb::renders)
