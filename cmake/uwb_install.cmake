# uwbsim as an installed CMake package (README.md, "Use uwbsim from your own C++ code"). With
# `cmake --install build --prefix P`:
#   P/bin/uwbsim                         the CLI (apps/CMakeLists.txt)
#   P/lib/libuwb_<folder>.a              the libraries, exported as uwb::<folder>
#   P/include/uwbsim/<folder>/*.h        their public headers (not internal/), so "model/classifier.h" works
#   P/share/uwbsim/{scenes,robots}       the built-in data; an installed uwbsim finds it (sim::DataDir)
#   P/lib/cmake/uwbsim/                  uwbsimConfig.cmake, uwbsimConfigVersion.cmake, uwbsimTargets.cmake
# tests/install checks all of it from a consumer's side.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(UWB_INSTALL_INCLUDEDIR "${CMAKE_INSTALL_INCLUDEDIR}/uwbsim")
set(UWB_INSTALL_DATADIR "${CMAKE_INSTALL_DATADIR}/uwbsim")
set(UWB_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/uwbsim")
# The data folder seen from the installed executable ("../share/uwbsim"): sim/ compiles it in, so an
# installed uwbsim finds its scenes wherever the prefix was put (`--prefix` may differ from
# CMAKE_INSTALL_PREFIX, the path between bin/ and share/ does not).
file(RELATIVE_PATH UWB_DATADIR_FROM_BINDIR "${CMAKE_INSTALL_FULL_BINDIR}"
     "${CMAKE_INSTALL_PREFIX}/${UWB_INSTALL_DATADIR}")

# uwb_setup_library(<target>): called by each library's folder (core/ .. pipeline/) after its add_library.
# Headers are included as "<folder>/x.h": from the source tree in the build, from include/uwbsim once
# installed. Position-independent code, so the static libraries can go into a shared object (a Python
# module). Exported as uwb::<folder>, the name of its ALIAS. The public headers are the folder's own *.h
# (internal/ ones stay out; none of them may be included by a public header), found by a glob so that a
# new header cannot be left out of the install.
function(uwb_setup_library target)
  get_filename_component(folder "${CMAKE_CURRENT_SOURCE_DIR}" NAME)
  target_include_directories(${target} PUBLIC "$<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>"
                                              "$<INSTALL_INTERFACE:${UWB_INSTALL_INCLUDEDIR}>")
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${folder} POSITION_INDEPENDENT_CODE ON)
  install(TARGETS ${target} EXPORT uwbsimTargets
          ARCHIVE DESTINATION "${CMAKE_INSTALL_LIBDIR}" LIBRARY DESTINATION "${CMAKE_INSTALL_LIBDIR}")
  file(GLOB headers CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.h")
  install(FILES ${headers} DESTINATION "${UWB_INSTALL_INCLUDEDIR}/${folder}")
endfunction()

# uwb_install_package(): the data and the package files; called once, after every library is added.
function(uwb_install_package)
  install(DIRECTORY "${PROJECT_SOURCE_DIR}/scenes" "${PROJECT_SOURCE_DIR}/robots"
          DESTINATION "${UWB_INSTALL_DATADIR}")
  install(EXPORT uwbsimTargets NAMESPACE uwb:: DESTINATION "${UWB_INSTALL_CMAKEDIR}")
  configure_package_config_file("${PROJECT_SOURCE_DIR}/cmake/uwbsimConfig.cmake.in"
                                "${PROJECT_BINARY_DIR}/uwbsimConfig.cmake"
                                INSTALL_DESTINATION "${UWB_INSTALL_CMAKEDIR}")
  # 0.x: a minor version may change the API.
  write_basic_package_version_file("${PROJECT_BINARY_DIR}/uwbsimConfigVersion.cmake"
                                   COMPATIBILITY SameMinorVersion)
  install(FILES "${PROJECT_BINARY_DIR}/uwbsimConfig.cmake" "${PROJECT_BINARY_DIR}/uwbsimConfigVersion.cmake"
          DESTINATION "${UWB_INSTALL_CMAKEDIR}")
endfunction()
