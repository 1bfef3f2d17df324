#pragma once
// The byte pipe to a target, one interface over QSerialPort and QTcpSocket.
//
// open() starts opening and returns at once: opened() or failed() follows from the event loop (never
// from inside open(), so a caller's state is consistent when the signal arrives). received() carries
// every chunk of incoming bytes; failed() means the link is down (open failure, ReadError,
// ResourceError, the peer closed the socket) and is emitted once per open. close() is silent.
// A transport lives in, and is used from, one thread (the link thread).
#include <QByteArray>
#include <QObject>
#include <QString>
#include <QStringList>
#include <memory>

#include "hardware/link_endpoint.h"

namespace smc::hardware {

class Transport : public QObject {
  Q_OBJECT
 public:
  using QObject::QObject;
  virtual void open() = 0;
  virtual void close() = 0;
  /// Queues bytes for sending; false if the transport is not open.
  virtual bool write(const QByteArray& bytes) = 0;
  virtual bool is_open() const = 0;
  virtual QString describe() const = 0;

 signals:
  void opened();
  void received(const QByteArray& bytes);
  void failed(const QString& reason);
};

/// A serial or TCP transport for the endpoint.
std::unique_ptr<Transport> make_transport(const LinkEndpoint& endpoint);

/// The serial ports the system knows (QSerialPortInfo), e.g. for a port list in the GUI.
QStringList available_serial_ports();

}  // namespace smc::hardware
