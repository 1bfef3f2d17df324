#include <QCoreApplication>
#include <QTimer>
#include <cstdio>

#include "app/link_cli.h"
#include "hardware/transport.h"

namespace smc::app {

using namespace smc::hardware;

// Runs `body` once the link is ready; every path ends the event loop with an exit code.
int with_link(const LinkArgs& a, std::function<void(TargetLink&, std::function<void(int)>)> body) {
  LinkEndpoint ep;
  QString err;
  if (!parse_endpoint(QString::fromStdString(a.endpoint), ep, err)) {
    std::fprintf(stderr, "smc-link: %s\n", qPrintable(err));
    return 2;
  }
  LinkOptions o = a.link;
  o.handshake_timeout_ms = a.handshake_timeout_ms > 0 ? a.handshake_timeout_ms : a.connect_timeout_s * 1000;
  o.connect_timeout_ms = a.connect_timeout_s * 1000;
  o.auto_reconnect = a.reconnect;
  o.key_file = QString::fromStdString(a.key_file);
  if (const QString bad = check_link_options(o); !bad.isEmpty()) {
    std::fprintf(stderr, "smc-link: %s\n", qPrintable(bad));
    return 2;
  }
  TargetLink link;
  int code = 1;
  bool started = false;
  bool finished = false;
  const auto done = [&](int c) {
    if (finished) return;
    finished = true;
    code = c;
    QTimer::singleShot(0, [] { QCoreApplication::exit(0); });
  };
  // --reconnect: until the first handshake, a failed or lost connection is tried again (the link's
  // backoff) for --connect-timeout in all; once the command is under way a loss ends it (exit 1),
  // and a run is never started again.
  if (a.reconnect)
    QTimer::singleShot(a.connect_timeout_s * 1000, &link, [&] {
      if (!started) {
        std::fprintf(stderr, "smc-link: no connection within %d s\n", a.connect_timeout_s);
        done(1);
      }
    });
  QObject::connect(&link, &TargetLink::state_changed, [&](LinkState s, const QString& why) {
    if (s == LinkState::ready && !started) {
      started = true;
      std::fprintf(stderr, "smc-link: connected to %s (%s)\n", qPrintable(ep.to_string()), qPrintable(why));
      body(link, done);
    } else if (s == LinkState::disconnected) {
      std::fprintf(stderr, "smc-link: disconnected: %s\n", qPrintable(why));
      if (!a.reconnect || started) done(1);
    }
  });
  link.connect_to(ep, o);
  QCoreApplication::exec();
  QObject::disconnect(&link, nullptr, nullptr, nullptr);
  link.disconnect_from();
  return code;
}

void report_upload(const UploadResult& r) {
  std::fprintf(stderr, "smc-link: %s\n", qPrintable(r.message));
}

}  // namespace smc::app
