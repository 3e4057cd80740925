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
          VTK::ImagingCore X11::X11 PkgConfig::TRAJEX_THEORA)
# VTK's object factories (the OpenGL render window, the context device) register through the
# module autoinit mechanism.
vtk_module_autoinit(TARGETS trajex_vis MODULES VTK::RenderingOpenGL2 VTK::RenderingContextOpenGL2
  VTK::RenderingFreeType VTK::InteractionStyle)
trajex_set_warnings(trajex_vis)
trajex_install_library(trajex_vis)
