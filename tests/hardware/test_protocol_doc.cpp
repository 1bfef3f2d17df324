// docs/protocol.md is enough to implement the protocol: the schema hash computed from the document's
// tables alone (its Markdown parsed here, the recipe of "Schema hash" applied by an FNV-1a of this
// file's own) equals the code's, and the hash the document prints. The generated sections themselves
// are compared with the code by the ctest protocol_doc (smc-protocol-doc --check).
#include <QFile>
#include <QRegularExpression>
#include <QStringList>
#include <QTest>

#include <bit>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "hardware/protocol/params.h"
#include "hardware/protocol/schema.h"

namespace {

struct Fnv {
  std::uint32_t h = 2166136261u;
  void byte(std::uint8_t b) { h = (h ^ b) * 16777619u; }
  void u16(unsigned v) {
    byte(static_cast<std::uint8_t>(v & 0xFF));
    byte(static_cast<std::uint8_t>(v >> 8));
  }
  void text(const QString& s) {
    for (const char c : s.toStdString()) byte(static_cast<std::uint8_t>(c));
    byte(0);
  }
  void f64(double v) {
    const auto bits = std::bit_cast<std::uint64_t>(v);
    for (int i = 0; i < 8; ++i) byte(static_cast<std::uint8_t>(bits >> (8 * i)));
  }
};

// The lines between the markers of a generated section.
QStringList section(const QStringList& doc, const QString& name) {
  QStringList out;
  bool in = false;
  for (const QString& line : doc) {
    if (line.startsWith(QStringLiteral("<!-- generated: %1 ").arg(name))) {
      in = true;
      continue;
    }
    if (in && line == QStringLiteral("<!-- end generated: %1 -->").arg(name)) return out;
    if (in) out << line;
  }
  return {};
}

// The cells of a table row "| a | b |" without the backticks; empty for a non-row or the rule line.
QStringList cells(const QString& line) {
  if (!line.startsWith(QLatin1Char('|')) || line.startsWith(QStringLiteral("|---"))) return {};
  QStringList c = line.split(QLatin1Char('|'));
  c = c.mid(1, c.size() - 2);
  for (QString& s : c) s = s.trimmed().remove(QLatin1Char('`'));
  return c;
}

double number(const QString& s) {
  const std::string t = s.toStdString();
  char* end = nullptr;
  const double v = std::strtod(t.c_str(), &end);  // reads "inf" and the shortest round-trip forms
  if (end == t.c_str() || *end != '\0') qFatal("not a number: %s", t.c_str());
  return v;
}

bool yes(const QString& s) {
  if (s != QLatin1String("yes") && s != QLatin1String("no")) qFatal("not yes/no: %s", qPrintable(s));
  return s == QLatin1String("yes");
}

}  // namespace

class TestProtocolDoc : public QObject {
  Q_OBJECT

 private slots:
  void schemaHashFromTheDocumentAlone() {
    QFile f(QStringLiteral(SMC_PROTOCOL_DOC));
    QVERIFY2(f.open(QIODevice::ReadOnly), qPrintable(f.fileName()));
    const QStringList doc = QString::fromUtf8(f.readAll()).split(QLatin1Char('\n'));
    const QStringList params = section(doc, QStringLiteral("params"));
    const QStringList kinds = section(doc, QStringLiteral("kinds"));
    QVERIFY2(!params.isEmpty(), "docs/protocol.md has no generated section \"params\"");
    QVERIFY2(!kinds.isEmpty(), "docs/protocol.md has no generated section \"kinds\"");

    // 1. The parameter tables: "**Table N `name`**", then rows | row | key | unit | min | max |
    // min incl. | max incl. | integer | default | values |. Each table's section byte and row count first.
    struct Row {
      QString key, unit;
      double min, max, def;
      std::uint8_t flags;
    };
    QList<std::pair<int, QList<Row>>> tables;
    const QRegularExpression table_head(QStringLiteral("^\\*\\*Table (\\d+) "));
    for (const QString& line : params) {
      const auto m = table_head.match(line);
      if (m.hasMatch()) {
        tables.append(std::pair<int, QList<Row>>(m.captured(1).toInt(), QList<Row>()));
        continue;
      }
      const QStringList c = cells(line);
      if (c.size() != 10 || c[0] == QLatin1String("row")) continue;
      QVERIFY(!tables.isEmpty());
      QCOMPARE(c[0].toInt(), tables.back().second.size());  // rows in order
      tables.back().second.append(
          {c[1], c[2], number(c[3]), number(c[4]), number(c[8]),
           static_cast<std::uint8_t>((yes(c[5]) ? 1 : 0) | (yes(c[6]) ? 2 : 0) | (yes(c[7]) ? 4 : 0))});
    }
    QCOMPARE(tables.size(), static_cast<qsizetype>(smc::protocol::kParamTableCount));
    Fnv h;
    for (const auto& [section_byte, rows] : tables) {
      QVERIFY(!rows.isEmpty());
      h.byte(static_cast<std::uint8_t>(section_byte));
      h.u16(static_cast<unsigned>(rows.size()));
      for (const Row& r : rows) {
        h.text(r.key);
        h.text(r.unit);
        h.f64(r.min);
        h.f64(r.max);
        h.f64(r.def);
        h.byte(r.flags);
      }
    }

    // 2., 3. The controller kinds (0x80) and the reference kinds (0x81): | index | name |.
    QList<QStringList> lists;
    for (const QString& line : kinds) {
      if (line.startsWith(QStringLiteral("**Controller kinds**")) ||
          line.startsWith(QStringLiteral("**Reference kinds**")))
        lists.append(QStringList());
      const QStringList c = cells(line);
      if (c.size() != 2 || c[0] == QLatin1String("index")) continue;
      QVERIFY(!lists.isEmpty());
      QCOMPARE(c[0].toInt(), lists.back().size());
      lists.back() << c[1];
    }
    QCOMPARE(lists.size(), 2);
    for (int i = 0; i < 2; ++i) {
      QVERIFY(!lists[i].isEmpty());
      h.byte(static_cast<std::uint8_t>(0x80 + i));
      h.u16(static_cast<unsigned>(lists[i].size()));
      for (const QString& name : lists[i]) h.text(name);
    }

    QCOMPARE(h.h, smc::protocol::schema_hash());
    // And the figure the document states, so a client can check its own computation.
    const QRegularExpression stated(QStringLiteral("schema hash of these tables.*`0x([0-9A-F]{8})`"));
    bool found = false;
    for (const QString& line : kinds) {
      const auto m = stated.match(line);
      if (!m.hasMatch()) continue;
      found = true;
      QCOMPARE(m.captured(1).toUInt(nullptr, 16), h.h);
    }
    QVERIFY2(found, "the kinds section states no schema hash");
  }
};

QTEST_APPLESS_MAIN(TestProtocolDoc)
#include "test_protocol_doc.moc"
