// The one CSV reader and writer (io/csv.h): RFC 4180 quoting both ways, comments as the formats use
// them, separators, line and column numbers in errors, the limits, and number parsing.
#include <QTest>
#include <string>
#include <vector>

#include "io/csv.h"

using namespace smc::io;

namespace {

struct Read {
  std::vector<CsvRecord> records;
  std::optional<CsvError> error;
};

Read read_all(std::string_view text, CsvOptions opt = {}) {
  Read r;
  CsvReader reader(text, opt);
  CsvRecord rec;
  while (reader.next(rec)) r.records.push_back(rec);
  r.error = reader.error();
  return r;
}

using Fields = std::vector<std::string>;

}  // namespace

class TestCsv : public QObject {
  Q_OBJECT
 private slots:
  void quotedFieldsHoldSeparatorsQuotesAndLineBreaks() {
    const auto r = read_all("a,\"b,c\",\"say \"\"hi\"\"\"\n\"two\nlines\",  x  ,\n");
    QVERIFY(!r.error);
    QCOMPARE(r.records.size(), std::size_t{2});
    QCOMPARE(r.records[0].fields, (Fields{"a", "b,c", "say \"hi\""}));
    QCOMPARE(r.records[1].fields, (Fields{"two\nlines", "x", ""}));
    QCOMPARE(r.records[1].line, std::size_t{2});
    QCOMPARE(r.records[1].end_line, std::size_t{3});
    QCOMPARE(r.records[1].columns, (std::vector<std::size_t>{1, 10, 14}));  // first non-blank
  }

  void commentsAndBlankLines() {
    const std::string_view text = "# head\n\n  \r\n1,2 # tail\n# end \"x\"\n3,4";
    CsvOptions opt;
    opt.inline_comments = true;
    const auto skipped = read_all(text, opt);
    QCOMPARE(skipped.records.size(), std::size_t{2});
    QCOMPARE(skipped.records[0].fields, (Fields{"1", "2"}));
    QCOMPARE(skipped.records[0].line, std::size_t{4});
    QVERIFY(!skipped.records[1].terminated);  // the text ends inside the last row
    CsvOptions report;
    report.report_comments = true;
    const auto kept = read_all(text, report);
    QCOMPARE(kept.records.size(), std::size_t{4});
    QVERIFY(kept.records[0].kind == CsvRecord::Kind::comment);
    QCOMPARE(std::string(kept.records[0].comment), std::string("# head"));
    QCOMPARE(kept.records[1].fields, (Fields{"1", "2 # tail"}));  // no inline comments here
    QCOMPARE(std::string(kept.records[2].comment), std::string("# end \"x\""));
    // A '#' inside quotes is text.
    QCOMPARE(read_all("\"#1\",2 # c\n", opt).records[0].fields, (Fields{"#1", "2"}));
  }

  void separators() {
    CsvOptions detect;
    detect.separator = Separator::detect;
    detect.inline_comments = true;
    const auto r = read_all("0;1\n0.1 \t 2   3\n0.2,4\n", detect);
    QCOMPARE(r.records[0].fields, (Fields{"0", "1"}));
    QCOMPARE(r.records[1].fields, (Fields{"0.1", "2", "3"}));
    QCOMPARE(r.records[2].fields, (Fields{"0.2", "4"}));
  }

  void errorsNameLineAndColumn() {
    const auto open = read_all("a,b\nc,\"d\n\n");
    QVERIFY(open.error);
    QCOMPARE(open.error->line, std::size_t{2});
    QCOMPARE(open.error->column, std::size_t{3});
    QVERIFY2(open.error->text().starts_with("line 2, column 3: a quoted field is not closed"),
             open.error->text().c_str());
    const auto after = read_all("\"a\"b\n");
    QVERIFY(after.error);
    QCOMPARE(after.error->column, std::size_t{4});
    QVERIFY2(after.error->message.find("after a quoted field") != std::string::npos,
             after.error->text().c_str());
  }

  void limitsAgainstHugeInputs() {
    CsvOptions opt;
    opt.max_fields = 3;
    const auto many = read_all("1,2,3\n1,2,3,4\n", opt);
    QCOMPARE(many.records.size(), std::size_t{1});
    QVERIFY(many.error && many.error->line == 2 && many.error->message.find("more than 3 fields") == 0);
    opt = {};
    opt.max_record_bytes = 16;
    const auto longq = read_all("\"" + std::string(100, 'x') + "\"\n", opt);
    QVERIFY(longq.error && longq.error->message.find("longer than 16 bytes") != std::string::npos);
    const auto longu = read_all(std::string(100, 'x') + "\n", opt);
    QVERIFY(longu.error && longu.error->line == 1);
  }

  void writerRoundTrips() {
    std::string out;
    CsvWriter w(out);
    const Fields texts{"plain", "a,b", "say \"hi\"", "two\nlines", " padded ", "#hash", ""};
    for (const auto& t : texts) w.field(t);
    w.end_row();
    w.number(0.1).number(1.0 / 3.0).number(-0.0).number(std::numeric_limits<double>::quiet_NaN());
    w.number(0.1f).number(1.23456789012, 9).fixed(0.5, 7).integer(std::uint64_t{18446744073709551615ull});
    w.integer(std::int64_t{-5});
    w.end_row();
    QCOMPARE(out.substr(out.find('\n', out.find("lines")) + 1),
             std::string("0.1,0.3333333333333333,-0,nan,0.1,1.23456789,0.5000000,18446744073709551615,-5\n"));
    const auto r = read_all(out);
    QVERIFY(!r.error);
    QCOMPARE(r.records[0].fields, texts);
    double third = 0.0;
    QVERIFY(parse_finite(r.records[1].fields[1], third));
    QCOMPARE(third, 1.0 / 3.0);  // shortest text, exact
  }

  void numbersFillTheWholeField() {
    double v = 0.0;
    QVERIFY(parse_finite("+2", v) && v == 2.0);
    QVERIFY(parse_finite("-1.5e3", v) && v == -1500.0);
    for (const char* bad : {"", "1.5x", "nan", "inf", "+-1", "++1", "0x10", "1 2"})
      QVERIFY2(!parse_finite(bad, v), bad);
    QVERIFY(parse_number("nan", v) && std::isnan(v));
    QVERIFY(parse_number("-inf", v) && std::isinf(v));
    std::uint64_t u = 0;
    QVERIFY(parse_u64("18446744073709551615", u) && u == 18446744073709551615ull);
    QVERIFY(!parse_u64("18446744073709551616", u) && !parse_u64("-1", u) && !parse_u64("1.0", u));
  }
};

QTEST_GUILESS_MAIN(TestCsv)
#include "test_csv.moc"
