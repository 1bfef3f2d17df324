#pragma once
// Where a target is: a serial port (USB CDC-ACM shows up as one; a pty too) or a TCP host:port.
//
// Text form, as typed in the GUI and on the command line:
//   serial: "/dev/ttyACM0", "/dev/ttyUSB0@921600", "COM3@115200" (baud after '@', default 921600;
//           flow control "+rtscts" after the baud: "/dev/ttyUSB0@3000000+rtscts")
//   TCP:    "tcp://127.0.0.1:5555" or "localhost:5555" (a host and a port)
#include <QString>

namespace smc::hardware {

enum class FlowControl { none, hardware, software };

struct LinkEndpoint {
  enum class Kind { serial, tcp } kind = Kind::serial;
  QString port_name;  ///< serial: the device path or port name
  qint32 baud = 921600;
  FlowControl flow = FlowControl::none;
  QString host;  ///< tcp
  quint16 tcp_port = 0;

  static LinkEndpoint serial(const QString& port, qint32 baud = 921600);
  static LinkEndpoint tcp(const QString& host, quint16 port);
  /// The text form above.
  QString to_string() const;
};

/// Parses the text form; on failure returns false and sets `error` to a message naming the problem.
bool parse_endpoint(const QString& text, LinkEndpoint& out, QString& error);

}  // namespace smc::hardware
