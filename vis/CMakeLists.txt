# trajex::vis — VTK scenes, charts and offscreen rendering. Public headers name VTK types only
# as forward declarations and smart pointers, so users include VTK only where they use it.
find_package(X11 REQUIRED)
add_library(trajex_vis
  src/display.cpp
  src/palette.cpp
  src/scene_view.cpp
  src/chart_view.cpp
  src/plots.cpp
  src/offscreen.cpp
  src/image.cpp
  src/image_compare.cpp
  src/theora_encoder.cpp
  src/ffmpeg_encoder.cpp
)
# libtheora and libogg for video (through pkg-config; Debian: libtheora-dev libogg-dev).
find_package(PkgConfig REQUIRED)
trajex_pkg_check_modules(TRAJEX_THEORA theoraenc ogg)
add_library(trajex::vis ALIAS trajex_vis)
target_link_libraries(trajex_vis
  PUBLIC trajex::segmentation VTK::CommonCore VTK::CommonDataModel
  PRIVATE VTK::CommonColor VTK::CommonTransforms VTK::FiltersCore VTK::FiltersSources
          VTK::FiltersGeneral VTK::RenderingCore VTK::RenderingOpenGL2 VTK::RenderingFreeType
          VTK::RenderingAnnotation VTK::RenderingContext2D VTK::RenderingContextOpenGL2
          VTK::InteractionStyle VTK::ChartsCore VTK::IOImage
          VTK::ImagingCore X11::X11 PkgConfig::TRAJEX_THEORA ${CMAKE_DL_LIBS})
# VTK's object factories (the OpenGL render window, the context device) register through the
# module autoinit mechanism.
vtk_module_autoinit(TARGETS trajex_vis MODULES VTK::RenderingOpenGL2 VTK::RenderingContextOpenGL2
  VTK::RenderingFreeType VTK::InteractionStyle)
trajex_set_warnings(trajex_vis)
trajex_install_library(trajex_vis)

# MP4 and WebM: FFmpeg's libraries (Debian: libavcodec-dev libavformat-dev libswscale-dev
# libavutil-dev) in a module of their own, which trajex_vis loads for the first such video:
# linked into trajex they would load about a hundred more shared libraries into every command
# (src/ffmpeg_video.h).
pkg_check_modules(TRAJEX_FFMPEG REQUIRED IMPORTED_TARGET libavcodec libavformat libswscale libavutil)
add_library(trajex_ffmpeg_video MODULE src/ffmpeg_video.cpp)
target_link_libraries(trajex_ffmpeg_video PRIVATE PkgConfig::TRAJEX_FFMPEG)
target_compile_features(trajex_ffmpeg_video PRIVATE cxx_std_20)
set_target_properties(trajex_ffmpeg_video PROPERTIES
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
trajex_set_warnings(trajex_ffmpeg_video)
install(TARGETS trajex_ffmpeg_video LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/trajex)
# Where trajex_vis looks for it: beside an installed program, then in this build tree.
file(RELATIVE_PATH ffmpeg_module_from_bindir ${CMAKE_INSTALL_FULL_BINDIR}
     ${CMAKE_INSTALL_FULL_LIBDIR}/trajex/${CMAKE_SHARED_MODULE_PREFIX}trajex_ffmpeg_video${CMAKE_SHARED_MODULE_SUFFIX})
target_compile_definitions(trajex_vis PRIVATE
  TRAJEX_FFMPEG_MODULE_FROM_BINDIR="${ffmpeg_module_from_bindir}"
  TRAJEX_FFMPEG_MODULE_BUILT="$<TARGET_FILE:trajex_ffmpeg_video>")
add_dependencies(trajex_vis trajex_ffmpeg_video)
