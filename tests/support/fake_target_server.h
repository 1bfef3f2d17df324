#pragma once
// A target in a few lines, for host-side tests: a loopback TCP server that decodes the host's frames
// and hands each to on_frame(); send() encodes one message to the host (nothing while `quiet`).
// Subclasses answer what their test needs.
#include <QTcpServer>
#include <QTcpSocket>
#include <array>
#include <cstdint>
#include <span>

#include "hardware/protocol/frame.h"
#include "hardware/protocol/messages.h"

namespace smc::test {

class FakeTargetServer : public QObject {
 public:
  FakeTargetServer() {
    server.listen(QHostAddress::LocalHost, 0);
    connect(&server, &QTcpServer::newConnection, this, [this] {
      sock = server.nextPendingConnection();
      connect(sock, &QTcpSocket::readyRead, this, [this] {
        const QByteArray b = sock->readAll();
        decoder.feed(std::span(reinterpret_cast<const std::uint8_t*>(b.constData()),
                               static_cast<std::size_t>(b.size())),
                     [this](const protocol::Frame& f) { on_frame(f); });
      });
    });
  }
  template <typename M>
  void send(const M& m) {
    std::array<std::uint8_t, protocol::kMaxFrameSize> buf{};
    const auto n = protocol::encode_message(m, buf);
    if (sock && !quiet) sock->write(reinterpret_cast<const char*>(buf.data()), static_cast<qint64>(n));
  }

  QTcpServer server;
  QTcpSocket* sock = nullptr;
  protocol::FrameDecoder decoder;
  bool quiet = false;  ///< send nothing (a target that went silent)

 protected:
  virtual void on_frame(const protocol::Frame& f) = 0;
};

}  // namespace smc::test
