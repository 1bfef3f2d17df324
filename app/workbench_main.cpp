// smc-workbench: the GUI. A thin shell over smc::ui::MainWindow plus the automation hooks
//   smc-workbench [--scenario FILE] [--session FILE] [--run | --run-all | --sweep PRESET |
//   --identify sim|DIR [--machine-set group.key=value ...]] [--screenshot out.png] [--export DIR] [--quit]
// which work headless (QT_QPA_PLATFORM=offscreen). Exit codes: 0 ok, 1 a file could not be
// written, 2 bad input (or no display). --help and --version need no display.
#include <QApplication>
#include <QBuffer>
#include <QCommandLineParser>
#include <QDockWidget>
#include <QLabel>
#include <QStatusBar>
#include <QTimer>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "ui/exporter.h"
#include "ui/ident_dock.h"
#include "ui/main_window.h"
#include "ui/sweep_dock.h"

namespace {

void set_identity() {
  QCoreApplication::setOrganizationName("smc-workbench");
  QCoreApplication::setApplicationName("smc-workbench");
  QCoreApplication::setApplicationVersion(SMC_VERSION);
}

// QGuiApplication takes "-session"/"--session ID" out of argv for X11 session management before any
// parser sees it (offscreen too), so "--session FILE" would be dropped silently. "--session=FILE" it
// leaves alone: rewrite the two-word form into it.
std::vector<std::string> protect_session_option(int argc, char** argv) {
  std::vector<std::string> args;
  for (int i = 0; i < argc; ++i) {
    const bool session = std::strcmp(argv[i], "--session") == 0 || std::strcmp(argv[i], "-session") == 0;
    if (session && i + 1 < argc) {
      args.push_back(std::string("--session=") + argv[++i]);
    } else {
      args.emplace_back(argv[i]);
    }
  }
  return args;
}

bool asks_only_for_text(int argc, char** argv) {
  for (int i = 1; i < argc; ++i)
    for (const char* flag : {"-h", "--help", "-?", "--help-all", "-v", "--version"})
      if (std::strcmp(argv[i], flag) == 0) return true;
  return false;
}

// Without a display the xcb platform plugin aborts the process with only "Aborted" to show for it.
bool has_display() {
  auto set = [](const char* var) {
    const char* v = std::getenv(var);
    return v && *v;
  };
  const char* platform = std::getenv("QT_QPA_PLATFORM");
  const bool windowed = !platform || !*platform || std::strncmp(platform, "xcb", 3) == 0 ||
                        std::strncmp(platform, "wayland", 7) == 0;
  return !windowed || set("DISPLAY") || set("WAYLAND_DISPLAY");  // offscreen, vnc, eglfs need none
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args = protect_session_option(argc, argv);
  std::vector<char*> argv_fixed;
  for (auto& a : args) argv_fixed.push_back(a.data());
  argv_fixed.push_back(nullptr);
  argc = static_cast<int>(args.size());
  argv = argv_fixed.data();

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
  const QCommandLineOption sweep("sweep",
                                 "Open the Sweep dock and run sweep preset NAME (resources/sweeps) at start; "
                                 "its summary goes to stdout.",
                                 "NAME");
  const QCommandLineOption identify(
      "identify",
      "Open the Identify dock and run its tests and fit at start: SOURCE 'sim' (the simulator, on the "
      "scenario's machine changed by --machine-set) or a folder of recordings (DIR/<test>/...); the "
      "estimates go to stdout.",
      "SOURCE");
  const QCommandLineOption machine_set("machine-set",
                                       "With --identify sim: the hidden machine differs from the scenario by "
                                       "group.key=value, which the fit does not see (repeatable).",
                                       "K=V");
  const QCommandLineOption quit("quit", "Quit when done.");
  cli.addOptions({scenario, session, run, run_all, sweep, identify, machine_set, shot, exp, quit});

  // --help and --version print text: they need no window system (process() prints and exits).
  if (asks_only_for_text(argc, argv)) {
    QCoreApplication text_app(argc, argv);
    set_identity();
    cli.process(text_app);
    return 0;
  }
  if (!has_display()) {
    std::fprintf(
        stderr,
        "smc-workbench: error: no display (DISPLAY and WAYLAND_DISPLAY are not set). Run it on a desktop, "
        "under xvfb-run, or with QT_QPA_PLATFORM=offscreen for the automation flags; `scripts/run` "
        "runs the headless paper experiment instead, and `smc-sim` is the command-line tool.\n");
    return 2;
  }

  QApplication app(argc, argv);
  set_identity();
  QApplication::setDesktopFileName("smc-workbench");
  cli.process(app);

  smc::ui::MainWindow w(!cli.isSet(quit));
  const bool automated = cli.isSet(quit) || cli.isSet(shot) || cli.isSet(exp);
  w.set_quiet(automated);
  w.show();
  auto fail = [&](const QString& msg, int code) {
    std::fprintf(stderr, "smc-workbench: error: %s\n", qPrintable(msg));
    if (cli.isSet(quit)) std::exit(code);
    w.statusBar()->showMessage(msg);  // an interactive start says it in the window too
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
  } else if (cli.isSet(sweep)) {
    auto* dock = w.findChild<smc::ui::SweepDock*>();
    if (auto* d = w.findChild<QDockWidget*>("sweepDock")) {
      d->show();
      d->raise();
      w.resizeDocks({d}, {620}, Qt::Horizontal);  // room for its figure
    }
    QObject::connect(
        &dock->runner(), &smc::ui::SweepRunner::finished, &app,
        [&, dock] {
          std::printf("sweep %s: %s (%s)\n", qPrintable(cli.value(sweep)),
                      qPrintable(dock->messageLabel()->text()),
                      qPrintable(dock->findChild<QLabel*>("sweepRate")->text()));
          finish();
        },
        Qt::SingleShotConnection);
    if (!dock->select_preset(cli.value(sweep)))
      fail("no sweep preset named " + cli.value(sweep), 2);
    else if (!dock->run())
      fail(dock->messageLabel()->text(), 2);
  } else if (cli.isSet(identify)) {
    auto* dock = w.findChild<smc::ui::IdentDock*>();
    if (auto* d = w.findChild<QDockWidget*>("identDock")) {
      d->show();
      d->raise();
      w.resizeDocks({d}, {620}, Qt::Horizontal);  // room for its plot and tables
    }
    const QString source = cli.value(identify);
    if (source == "sim") {
      dock->set_source(smc::ui::IdentDock::SourceKind::simulator);
      dock->set_hidden_machine(cli.values(machine_set));
    } else {
      dock->set_source(smc::ui::IdentDock::SourceKind::folder);
      dock->set_folder(source);
    }
    QObject::connect(
        &dock->runner(), &smc::ui::IdentRunner::finished, &app,
        [&, dock, source] {  // source by value: the lambda runs after this block's scope
          const QString said = dock->messageLabel()->text();
          if (const auto& r = dock->runner().result()) {
            std::printf("identify %s: %s\n", qPrintable(source), qPrintable(said));
            for (const auto& p : r->params)
              std::printf("  %-26s %.6g +- %.2g %s%s\n", p.key.c_str(), p.value, p.standard_error,
                          p.unit.c_str(), p.at_bound ? "  AT BOUND" : "");
          } else {
            // The folder or the data could not identify: the message says why.
            std::fprintf(stderr, "smc-workbench: error: identify %s: %s\n", qPrintable(source),
                         qPrintable(said));
            code = 2;
          }
          QTimer::singleShot(0, &app, finish);  // after the layout requests the results posted
        },
        Qt::SingleShotConnection);
    if (!dock->run()) fail(dock->messageLabel()->text(), 2);
  } else if (automated) {
    QTimer::singleShot(0, &app, finish);
  }
  return app.exec();
}
