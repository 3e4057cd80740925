// trajex-gui: the desktop application.
// `trajex-gui [--widget-views] [--exit-after-first-frame] [FILE.bvh|FILE.amc|SCENE.json]`.

#include <QApplication>
#include <QCommandLineParser>
#include <QSurfaceFormat>
#include <QTimer>
#include <cstdio>
#include <cstdlib>

#include "main_window.h"
#include "memory_reuse.h"
#include "surface_format.h"
#include "trajex/core/version.h"

int main(int argc, char** argv) {
  trajex::gui::keepFreedMemoryForReuse();
  // VTK's OpenGL2 backend needs a 3.2 core profile context; it must be the default before the
  // first widget is made.
  QSurfaceFormat::setDefaultFormat(trajex::gui::vtkSurfaceFormat());
  QApplication app(argc, argv);
  QApplication::setOrganizationName("trajex");
  QApplication::setApplicationName("trajex");
  QApplication::setApplicationVersion(trajex::kVersion);
  QCommandLineParser parser;
  parser.setApplicationDescription("trajex: motion-capture analysis and stylisation");
  parser.addHelpOption();
  parser.addVersionOption();
  const QCommandLineOption widgetViews(
      "widget-views",
      "Draw the 3D view and the plots as OpenGL widgets instead of native windows "
      "(slower without a GPU driver; for platforms where native child windows "
      "misbehave).");
  parser.addOption(widgetViews);
  const QCommandLineOption exitAfterFirstFrame(
      "exit-after-first-frame",
      "Quit as soon as the opened file's first frame is on screen, printing \"first frame\" "
      "(for measuring how long a user waits, e.g. trajex_gui_bench).");
  parser.addOption(exitAfterFirstFrame);
  parser.addPositionalArgument("file", "A take (BVH, ASF/AMC) or a scene file to open.", "[file]");
  parser.process(app);
  trajex::gui::MainWindow window(parser.isSet(widgetViews) ? trajex::gui::VtkSurface::Widget
                                                           : trajex::gui::VtkSurface::NativeWindow);
  window.resize(1440, 900);
  window.show();
  if (parser.isSet(exitAfterFirstFrame))
    QObject::connect(&window.view3d().vtk(), &trajex::gui::VtkBridge::painted, &window, [&window] {
      if (!window.sceneView()) return;  // not the opened file's frame yet
      std::fputs("first frame\n", stdout);
      std::fflush(stdout);
      std::_Exit(0);  // at once: what follows the first frame is not part of the wait
    });
  if (!parser.positionalArguments().isEmpty()) {
    const QString path = parser.positionalArguments().first();
    QTimer::singleShot(0, &window, [&window, path] {
      path.endsWith(".json") ? window.openScene(path) : window.openFile(path);
    });
  }
  return QApplication::exec();
}
