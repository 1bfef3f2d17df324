#include "hardware/byte_inspector.h"

namespace smc::hardware {

void ByteInspector::record(Direction direction, const QByteArray& bytes, qint64 t_ms) {
  if (bytes.isEmpty() || capacity_ <= 0) return;
  QByteArray kept = bytes.size() > capacity_ ? bytes.right(capacity_) : bytes;
  // Consecutive chunks in one direction within a millisecond are one chunk (a burst of telemetry).
  if (!chunks_.empty() && chunks_.back().direction == direction && chunks_.back().t_ms == t_ms)
    chunks_.back().bytes += kept;
  else
    chunks_.push_back(Chunk{direction, t_ms, kept});
  size_ += kept.size();
  while (size_ > capacity_ && !chunks_.empty()) {
    Chunk& front = chunks_.front();
    const qsizetype excess = size_ - capacity_;
    if (front.bytes.size() <= excess) {
      size_ -= front.bytes.size();
      chunks_.pop_front();
    } else {
      front.bytes.remove(0, excess);
      size_ -= excess;
    }
  }
}

QString hex_lines(const QByteArray& bytes) {
  QString out;
  for (qsizetype off = 0; off < bytes.size(); off += 16) {
    QString hex, ascii;
    for (qsizetype i = 0; i < 16; ++i) {
      if (off + i < bytes.size()) {
        const auto b = static_cast<unsigned char>(bytes[off + i]);
        hex += QStringLiteral("%1 ").arg(b, 2, 16, QLatin1Char('0')).toUpper();
        ascii += (b >= 0x20 && b < 0x7F) ? QChar(b) : QChar('.');
      } else {
        hex += QStringLiteral("   ");
      }
      if (i == 7) hex += QLatin1Char(' ');
    }
    out += QStringLiteral("%1  %2 |%3|\n").arg(off, 8, 16, QLatin1Char('0')).arg(hex, ascii);
  }
  return out;
}

QString ByteInspector::hex_dump() const {
  QString out;
  for (const auto& c : chunks_) {
    out += QStringLiteral("[%1 s] %2 %3 bytes\n")
               .arg(static_cast<double>(c.t_ms) / 1000.0, 0, 'f', 3)
               .arg(c.direction == Direction::rx ? QStringLiteral("RX") : QStringLiteral("TX"))
               .arg(c.bytes.size());
    out += hex_lines(c.bytes);
  }
  return out;
}

}  // namespace smc::hardware
