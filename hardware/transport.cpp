#include "hardware/transport.h"

#include <QSerialPort>
#include <QSerialPortInfo>
#include <QTcpSocket>
#include <QTimer>

namespace smc::hardware {
namespace {

class SerialTransport final : public Transport {
 public:
  explicit SerialTransport(const LinkEndpoint& e) : endpoint_(e) {
    connect(&port_, &QSerialPort::readyRead, this, [this] { emit received(port_.readAll()); });
    connect(&port_, &QSerialPort::errorOccurred, this, [this](QSerialPort::SerialPortError err) {
      // Only errors that mean the device is gone or unusable take the link down.
      if (err == QSerialPort::ReadError || err == QSerialPort::ResourceError ||
          err == QSerialPort::WriteError || err == QSerialPort::PermissionError ||
          err == QSerialPort::DeviceNotFoundError)
        if (!opening_) fail(port_.errorString());  // open() reports its own failure, with the port name
    });
  }
  void open() override {
    failed_ = false;
    port_.setPortName(endpoint_.port_name);
    port_.setBaudRate(endpoint_.baud);
    port_.setDataBits(QSerialPort::Data8);
    port_.setParity(QSerialPort::NoParity);
    port_.setStopBits(QSerialPort::OneStop);
    port_.setFlowControl(endpoint_.flow == FlowControl::hardware   ? QSerialPort::HardwareControl
                         : endpoint_.flow == FlowControl::software ? QSerialPort::SoftwareControl
                                                                   : QSerialPort::NoFlowControl);
    opening_ = true;
    const bool ok = port_.open(QIODevice::ReadWrite);
    opening_ = false;
    const QString why = ok ? QString() : port_.errorString();
    QTimer::singleShot(0, this, [this, ok, why] {
      if (ok) {
        emit opened();
      } else {
        fail(QStringLiteral("cannot open %1: %2").arg(endpoint_.port_name, why));
      }
    });
  }
  void close() override {
    failed_ = true;  // no failed() after a deliberate close
    if (port_.isOpen()) port_.close();
  }
  bool write(const QByteArray& bytes) override {
    return port_.isOpen() && port_.write(bytes) == bytes.size();
  }
  bool is_open() const override { return port_.isOpen(); }
  QString describe() const override { return endpoint_.to_string(); }

 private:
  void fail(const QString& why) {
    if (failed_) return;
    failed_ = true;
    if (port_.isOpen()) port_.close();
    emit failed(why);
  }
  LinkEndpoint endpoint_;
  QSerialPort port_;
  bool failed_ = false;
  bool opening_ = false;
};

class TcpTransport final : public Transport {
 public:
  explicit TcpTransport(const LinkEndpoint& e) : endpoint_(e) {
    socket_.setSocketOption(QAbstractSocket::LowDelayOption, 1);
    connect(&socket_, &QTcpSocket::connected, this, [this] {
      socket_.setSocketOption(QAbstractSocket::LowDelayOption, 1);
      emit opened();
    });
    connect(&socket_, &QTcpSocket::readyRead, this, [this] { emit received(socket_.readAll()); });
    connect(&socket_, &QTcpSocket::errorOccurred, this,
            [this](QAbstractSocket::SocketError) { fail(socket_.errorString()); });
    connect(&socket_, &QTcpSocket::disconnected, this,
            [this] { fail(QStringLiteral("the target closed the connection")); });
  }
  void open() override {
    failed_ = false;
    socket_.abort();
    socket_.connectToHost(endpoint_.host, endpoint_.tcp_port);
  }
  void close() override {
    failed_ = true;
    socket_.abort();
  }
  bool write(const QByteArray& bytes) override {
    return socket_.state() == QAbstractSocket::ConnectedState && socket_.write(bytes) == bytes.size();
  }
  bool is_open() const override { return socket_.state() == QAbstractSocket::ConnectedState; }
  QString describe() const override { return endpoint_.to_string(); }

 private:
  void fail(const QString& why) {
    if (failed_) return;
    failed_ = true;
    socket_.abort();
    emit failed(why);
  }
  LinkEndpoint endpoint_;
  QTcpSocket socket_;
  bool failed_ = false;
};

}  // namespace

std::unique_ptr<Transport> make_transport(const LinkEndpoint& endpoint) {
  if (endpoint.kind == LinkEndpoint::Kind::tcp) return std::make_unique<TcpTransport>(endpoint);
  return std::make_unique<SerialTransport>(endpoint);
}

QStringList available_serial_ports() {
  QStringList names;
  for (const auto& info : QSerialPortInfo::availablePorts()) names << info.systemLocation();
  return names;
}

}  // namespace smc::hardware
