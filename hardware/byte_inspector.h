#pragma once
// The raw byte inspector: the most recent link traffic in both directions, for debugging a target
// ("is it sending anything? is that a frame?"). A bounded ring of chunks, each with its direction and
// the time it was seen; hex_dump() renders it oldest first like `hexdump -C`, 16 bytes a line.
//
// Inputs: record(direction, bytes, t_ms). Outputs: hex_dump(). Memory: at most capacity_bytes of
// payload are kept (older chunks, or the front of one oversized chunk, are dropped).
#include <QByteArray>
#include <QString>
#include <deque>

namespace smc::hardware {

class ByteInspector {
 public:
  enum class Direction { rx, tx };
  explicit ByteInspector(qsizetype capacity_bytes = 4096) : capacity_(capacity_bytes) {}

  void record(Direction direction, const QByteArray& bytes, qint64 t_ms);
  /// One block per chunk: "[12.345 s] RX 21 bytes" then hex + ASCII lines.
  QString hex_dump() const;
  qsizetype size_bytes() const { return size_; }
  void clear() {
    chunks_.clear();
    size_ = 0;
  }

 private:
  struct Chunk {
    Direction direction;
    qint64 t_ms;
    QByteArray bytes;
  };
  std::deque<Chunk> chunks_;
  qsizetype capacity_;
  qsizetype size_ = 0;
};

/// `hexdump -C` style lines for `bytes` (offsets from 0), shared with tests.
QString hex_lines(const QByteArray& bytes);

}  // namespace smc::hardware
