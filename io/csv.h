#pragma once
// The one CSV reader and writer of every tabular file: load profiles, reference tables, hardware
// recordings, samples.csv and the workbench's exports. Host-only, std only (no Qt, no exceptions
// thrown to the caller except std::bad_alloc).
//
// Reader. Input: the file's text and CsvOptions. Output: records, one at a time (CsvReader::next):
//   - fields: RFC 4180 - a field starting with '"' is quoted, may hold separators, '#', line breaks,
//     and "" for a quote; blanks around an unquoted field are trimmed; '\r' before '\n' is ignored;
//   - comments: a line whose first non-blank character is '#' is a comment record (kind comment, its
//     text from the '#' on) when CsvOptions::report_comments, else skipped; with inline_comments a '#'
//     outside quotes also ends a row's content (load profiles and reference tables use both);
//   - blank lines are skipped; each record says its first line, each field its 1-based column (bytes),
//     and whether a line break ended it (a file cut off mid-row ends with an unterminated record);
//   - separator: ',' or ';' or runs of blanks (Separator::blanks), or per line (Separator::detect:
//     ',' if the line holds one, else ';' if it holds one, else blanks);
//   - errors (CsvError: line, column, message): a quote left open, text after a closing quote, a
//     record longer than max_record_bytes or with more than max_fields fields (limits against huge
//     inputs; files are limited in size by their readers before they are read).
// Writer (CsvWriter): appends rows to a string: a text field quoted as RFC 4180 when it holds a
//   separator, quote, '#' at its start or line break; numbers as the shortest text that reads back to
//   the same double (or float), or with a given count of significant digits / decimals; NaN is "nan".
// Numbers (parse_finite, parse_number, parse_u64): the whole field must be the number ("1.5x" is not);
//   a leading '+' is allowed; parse_finite refuses "nan" and "inf".
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace smc::io {

enum class Separator { comma, semicolon, blanks, detect };

struct CsvOptions {
  Separator separator = Separator::comma;
  bool report_comments = false;  ///< comment lines come back as records (else they are skipped)
  bool inline_comments = false;  ///< '#' outside quotes ends a row's content
  std::size_t max_fields = 4096;
  std::size_t max_record_bytes = std::size_t{1} << 20;
};

struct CsvError {
  std::size_t line = 0;    ///< 1-based
  std::size_t column = 0;  ///< 1-based, bytes
  std::string message;
  /// "line 3, column 7: a quoted field is not closed"
  std::string text() const;
};

struct CsvRecord {
  enum class Kind { row, comment };
  Kind kind = Kind::row;
  std::vector<std::string> fields;   ///< row: the fields (reused between records: capacity is kept)
  std::vector<std::size_t> columns;  ///< row: each field's 1-based column on its first line
  std::string_view comment;          ///< comment: the line from '#' on (a view into the text)
  std::size_t line = 0;              ///< the record's first line, 1-based
  std::size_t end_line = 0;  ///< the line it ends on (greater than line when a quoted field spans lines)
  bool terminated = true;    ///< a line break ended the record (false: the text ended inside it)
};

class CsvReader {
 public:
  explicit CsvReader(std::string_view text, CsvOptions options = {}) : text_(text), opt_(options) {}

  /// The next record; false at the end of the text or on an error (then error() is set).
  bool next(CsvRecord& record);
  const std::optional<CsvError>& error() const { return error_; }
  /// Lines read so far (all of them, once next() has returned false without an error).
  std::size_t lines() const { return line_; }

 private:
  bool fail(std::size_t line, std::size_t column, std::string message);
  std::string_view text_;
  CsvOptions opt_;
  std::size_t pos_ = 0;
  std::size_t line_ = 0;  // lines started so far
  std::optional<CsvError> error_;
};

/// Leading and trailing blanks (' ', '\t', '\r', '\v', '\f') removed.
std::string_view trim(std::string_view s);
/// A finite double filling the whole field (optional leading '+').
bool parse_finite(std::string_view field, double& out);
/// As parse_finite, but "nan", "inf", "-inf" are numbers too (recordings write NaN as "nan").
bool parse_number(std::string_view field, double& out);
/// An unsigned decimal integer filling the whole field.
bool parse_u64(std::string_view field, std::uint64_t& out);
/// %.*g text of v (`significant` digits, 6 for messages).
std::string format_number(double v, int significant = 6);

class CsvWriter {
 public:
  /// Appends to `out`; `separator` between fields.
  explicit CsvWriter(std::string& out, char separator = ',') : out_(out), sep_(separator) {}

  CsvWriter& field(std::string_view text);
  CsvWriter& number(double v);                   ///< shortest round-trip text
  CsvWriter& number(float v);                    ///< shortest text that reads back to the float
  CsvWriter& number(double v, int significant);  ///< as %.*g
  CsvWriter& fixed(double v, int decimals);      ///< as %.*f
  CsvWriter& integer(std::uint64_t v);
  CsvWriter& integer(std::int64_t v);
  /// Ends the row with '\n'.
  void end_row();

 private:
  void separate();
  std::string& out_;
  char sep_;
  bool first_ = true;
};

/// `text` as one CSV field (quoted as RFC 4180 when needed).
std::string csv_field(std::string_view text, char separator = ',');

}  // namespace smc::io
