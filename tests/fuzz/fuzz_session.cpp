// libFuzzer target of the session reader (ui/session_io.h: JSON text or CBOR; seeds of both in
// corpus/session), which needs no QApplication. Checked
// (trapping on failure, under ASan/UBSan): nothing throws or aborts; an accepted session written
// back (with its data) reads again, with the same runs and samples.
#include <QByteArray>
#include <QString>
#include <cstddef>
#include <cstdint>
#include <variant>

#include "ui/exporter.h"
#include "ui/session_io.h"

using namespace smc::ui;

// session_io.cpp's save path calls this; the fuzzer never saves, and linking ui/exporter.cpp would
// bring in the plotting and MAT libraries.
QString smc::ui::write_file_atomic(const QString&, const QByteArray&) {
  return QStringLiteral("not in the fuzzer");
}

namespace {

void check(bool ok) {
  if (!ok) __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const QByteArray bytes(reinterpret_cast<const char*>(data), static_cast<qsizetype>(size));
  const auto r = session_from_bytes(bytes);
  const auto* s = std::get_if<Session>(&r);
  if (!s) return 0;
  const auto again = session_from_bytes(session_to_bytes(*s, true));
  check(std::holds_alternative<Session>(again));
  const Session& b = std::get<Session>(again);
  check(b.runs.size() == s->runs.size());
  for (std::size_t i = 0; i < b.runs.size(); ++i) {
    check(b.runs[i].name == s->runs[i].name && b.runs[i].samples.size() == s->runs[i].samples.size());
    check(b.runs[i].has_data == s->runs[i].has_data);
  }
  return 0;
}
