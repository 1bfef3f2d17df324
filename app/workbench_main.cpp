// smc-workbench: the GUI. A thin shell over smc::ui::MainWindow plus the automation hooks
//   smc-workbench [--scenario FILE] [--session FILE] [--run | --run-all] [--screenshot out.png] [--export
//   DIR] [--quit]
// which work headless (QT_QPA_PLATFORM=offscreen). Exit codes: 0 ok, 1 a file could not be
// written, 2 bad input.
#include <QApplication>
#include <QBuffer>
#include <QCommandLineParser>
#include <QTimer>
#include <cstdio>
#include <cstdlib>

#include "ui/exporter.h"
#include "ui/main_window.h"

int main(int argc, char** argv) {
  QApplication app(argc, argv);
  QApplication::setOrganizationName("smc-workbench");
  QApplication::setApplicationName("smc-workbench");
  QApplication::setApplicationVersion(SMC_VERSION);
  QApplication::setDesktopFileName("smc-workbench");

  QCommandLineParser cli;
  cli.setApplicationDescription("Tuning workbench for sliding-mode position control of an induction machine");
  cli.addHelpOption();
  cli.addVersionOption();
  const QCommandLineOption scenario("scenario", "Load a scenario file (JSON).", "FILE");
  const QCommandLineOption session("session", "Open a session file.", "FILE");
  const QCommandLineOption run("run", "Run the scenario at start.");
  const QCommandLineOption run_all("run-all", "Run the paper's four controllers on the scenario at start.");
  const QCommandLineOption shot("screenshot", "After the run(s), save a screenshot of the window (PNG).",
                                "FILE");
  const QCommandLineOption exp("export", "After the run(s), export CSV, MAT, plots and metrics into DIR.",
                               "DIR");
  const QCommandLineOption quit("quit", "Quit when done.");
  cli.addOptions({scenario, session, run, run_all, shot, exp, quit});
  cli.process(app);

  smc::ui::MainWindow w(!cli.isSet(quit));
  const bool automated = cli.isSet(quit) || cli.isSet(shot) || cli.isSet(exp);
  w.set_quiet(automated);
  w.show();
  auto fail = [&](const QString& msg, int code) {
    std::fprintf(stderr, "smc-workbench: error: %s\n", qPrintable(msg));
    if (cli.isSet(quit)) std::exit(code);
  };
  if (cli.isSet(session))
    if (QString e = w.open_session(cli.value(session)); !e.isEmpty()) fail(e, 2);
  if (cli.isSet(scenario))
    if (QString e = w.load_scenario_file(cli.value(scenario)); !e.isEmpty()) fail(e, 2);

  int code = 0;
  auto finish = [&] {
    if (cli.isSet(exp))
      if (QString e = w.export_all(cli.value(exp)); !e.isEmpty()) {
        fail(e, 1);
        code = 1;
      }
    if (cli.isSet(shot)) {
      QByteArray png;
      QBuffer buf(&png);
      buf.open(QIODevice::WriteOnly);
      w.screenshot().save(&buf, "PNG");
      if (QString e = smc::ui::write_file_atomic(cli.value(shot), png); !e.isEmpty()) {
        fail(e, 1);
        code = 1;
      }
    }
    if (cli.isSet(quit)) QApplication::exit(code);
  };
  if (cli.isSet(run) || cli.isSet(run_all)) {
    QObject::connect(&w, &smc::ui::MainWindow::idle, &app, finish, Qt::SingleShotConnection);
    if (!(cli.isSet(run_all) ? w.run_all_controllers() : w.start_run())) fail("the scenario cannot run", 2);
  } else if (automated) {
    QTimer::singleShot(0, &app, finish);
  }
  return app.exec();
}
