#include "hardware/link_endpoint.h"

#include <QRegularExpression>

namespace smc::hardware {

LinkEndpoint LinkEndpoint::serial(const QString& port, qint32 baud) {
  LinkEndpoint e;
  e.kind = Kind::serial;
  e.port_name = port;
  e.baud = baud;
  return e;
}

LinkEndpoint LinkEndpoint::tcp(const QString& host, quint16 port) {
  LinkEndpoint e;
  e.kind = Kind::tcp;
  e.host = host;
  e.tcp_port = port;
  return e;
}

QString LinkEndpoint::to_string() const {
  if (kind == Kind::tcp) return QStringLiteral("tcp://%1:%2").arg(host).arg(tcp_port);
  QString s = QStringLiteral("%1@%2").arg(port_name).arg(baud);
  if (flow == FlowControl::hardware) s += QStringLiteral("+rtscts");
  if (flow == FlowControl::software) s += QStringLiteral("+xonxoff");
  return s;
}

bool parse_endpoint(const QString& text_in, LinkEndpoint& out, QString& error) {
  const QString text = text_in.trimmed();
  if (text.isEmpty()) {
    error = QStringLiteral("no port or host:port given");
    return false;
  }
  // TCP: an explicit scheme, or host:port where the port is all digits and the host no path.
  static const QRegularExpression tcp_re(QStringLiteral(R"(^(?:tcp://)?(\[[^\]]+\]|[^/:@]+):(\d+)$)"));
  const bool explicit_tcp = text.startsWith(QStringLiteral("tcp://"));
  if (const auto m = tcp_re.match(text); m.hasMatch()) {
    bool ok = false;
    const uint port = m.captured(2).toUInt(&ok);
    if (!ok || port == 0 || port > 65535) {
      error = QStringLiteral("TCP port '%1' is not in 1..65535").arg(m.captured(2));
      return false;
    }
    QString host = m.captured(1);
    if (host.startsWith('[')) host = host.mid(1, host.size() - 2);
    out = LinkEndpoint::tcp(host, static_cast<quint16>(port));
    return true;
  }
  if (explicit_tcp) {
    error = QStringLiteral("'%1' is not tcp://host:port").arg(text);
    return false;
  }
  // Serial: path[@baud][+rtscts|+xonxoff]
  static const QRegularExpression serial_re(
      QStringLiteral(R"(^([^@+]+)(?:@(\d+))?(?:\+(rtscts|xonxoff))?$)"));
  const auto m = serial_re.match(text);
  if (!m.hasMatch()) {
    error = QStringLiteral("'%1' is neither a serial port (path[@baud][+rtscts]) nor host:port").arg(text);
    return false;
  }
  out = LinkEndpoint::serial(m.captured(1));
  if (!m.captured(2).isEmpty()) {
    bool ok = false;
    const qlonglong baud = m.captured(2).toLongLong(&ok);
    if (!ok || baud < 50 || baud > 100'000'000) {
      error = QStringLiteral("baud rate '%1' is not in 50..100000000").arg(m.captured(2));
      return false;
    }
    out.baud = static_cast<qint32>(baud);
  }
  if (m.captured(3) == QStringLiteral("rtscts")) out.flow = FlowControl::hardware;
  if (m.captured(3) == QStringLiteral("xonxoff")) out.flow = FlowControl::software;
  return true;
}

}  // namespace smc::hardware
