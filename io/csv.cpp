#include "io/csv.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <type_traits>

namespace smc::io {

namespace {

bool is_blank(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}

// The separator of the physical line starting at `from` (Separator::detect looks at it up to its
// line break or comment, quotes not considered: the formats that detect have no quoted separators).
char line_separator(std::string_view text, std::size_t from, const CsvOptions& opt) {
  switch (opt.separator) {
    case Separator::comma:
      return ',';
    case Separator::semicolon:
      return ';';
    case Separator::blanks:
      return ' ';
    case Separator::detect:
      break;
  }
  std::size_t end = text.find('\n', from);
  if (end == std::string_view::npos) end = text.size();
  std::string_view line = text.substr(from, end - from);
  if (opt.inline_comments) line = line.substr(0, line.find('#'));
  if (line.find(',') != std::string_view::npos) return ',';
  if (line.find(';') != std::string_view::npos) return ';';
  return ' ';
}

}  // namespace

std::string CsvError::text() const {
  return "line " + std::to_string(line) + ", column " + std::to_string(column) + ": " + message;
}

bool CsvReader::fail(std::size_t line, std::size_t column, std::string message) {
  error_ = CsvError{line, column, std::move(message)};
  pos_ = text_.size();
  return false;
}

bool CsvReader::next(CsvRecord& r) {
  if (error_) return false;
  const std::string_view t = text_;
  for (;;) {
    if (pos_ >= t.size()) return false;
    // One physical line at a time until a line holds a record.
    std::size_t line_start = pos_;
    ++line_;
    std::size_t i = line_start;
    while (i < t.size() && t[i] != '\n' && is_blank(t[i])) ++i;
    if (i >= t.size() || t[i] == '\n') {  // blank line
      pos_ = i < t.size() ? i + 1 : t.size();
      continue;
    }
    if (t[i] == '#') {
      std::size_t eol = t.find('\n', i);
      const bool terminated = eol != std::string_view::npos;
      if (!terminated) eol = t.size();
      pos_ = terminated ? eol + 1 : t.size();
      if (!opt_.report_comments) continue;
      std::string_view c = t.substr(i, eol - i);
      if (!c.empty() && c.back() == '\r') c.remove_suffix(1);
      r.kind = CsvRecord::Kind::comment;
      r.fields.clear();
      r.columns.clear();
      r.comment = c;
      r.line = r.end_line = line_;
      r.terminated = terminated;
      return true;
    }

    r.kind = CsvRecord::Kind::row;
    r.comment = {};
    r.line = line_;
    r.terminated = false;
    std::size_t used = 0;  // fields filled in r.fields (its strings are reused)
    const char sep = line_separator(t, line_start, opt_);
    bool blanks = sep == ' ';
    bool done = false;
    // Columns count from the start of the current physical line.
    std::size_t col_base = line_start;
    while (!done) {
      // Start of a field: skip blanks (in blank-separated mode they are the separator).
      while (i < t.size() && t[i] != '\n' && is_blank(t[i])) ++i;
      if (blanks && (i >= t.size() || t[i] == '\n' || (opt_.inline_comments && t[i] == '#'))) break;
      if (used >= opt_.max_fields)
        return fail(line_, i - col_base + 1,
                    "more than " + std::to_string(opt_.max_fields) + " fields in one record");
      if (used == r.fields.size()) {
        r.fields.emplace_back();
        r.columns.push_back(0);
      }
      std::string& f = r.fields[used];
      f.clear();
      r.columns[used] = i - col_base + 1;
      ++used;
      if (i < t.size() && t[i] == '"') {
        const std::size_t open_line = line_, open_col = i - col_base + 1;
        ++i;
        for (;;) {
          if (i >= t.size())
            return fail(open_line, open_col, "a quoted field is not closed (a '\"' is missing)");
          const char c = t[i];
          if (c == '"') {
            if (i + 1 < t.size() && t[i + 1] == '"') {
              f.push_back('"');
              i += 2;
              continue;
            }
            ++i;
            break;
          }
          if (i - line_start > opt_.max_record_bytes)
            return fail(open_line, open_col,
                        "a record longer than " + std::to_string(opt_.max_record_bytes) + " bytes");
          if (c == '\n') {
            ++line_;
            col_base = i + 1;
          }
          f.push_back(c);
          ++i;
        }
        while (i < t.size() && t[i] != '\n' && is_blank(t[i]) && t[i] != sep) ++i;
      } else {
        const std::size_t from = i;
        while (i < t.size() && t[i] != '\n' && t[i] != sep && !(blanks && is_blank(t[i])) &&
               !(opt_.inline_comments && t[i] == '#'))
          ++i;
        f.assign(trim(t.substr(from, i - from)));
      }
      if (i - line_start > opt_.max_record_bytes)
        return fail(r.line, 1, "a record longer than " + std::to_string(opt_.max_record_bytes) + " bytes");
      // After a field: a separator, the end of the line, or a comment.
      if (i >= t.size()) {
        done = true;
      } else if (t[i] == '\n') {
        done = true;
      } else if (opt_.inline_comments && t[i] == '#') {
        done = true;
      } else if (t[i] == sep || (blanks && is_blank(t[i]))) {
        ++i;
      } else {
        return fail(line_, i - col_base + 1,
                    std::string("unexpected '") + t[i] +
                        "' after a quoted field (a separator or the end of the line must follow it)");
      }
    }
    // The rest of the line (a comment) and its line break.
    std::size_t eol = t.find('\n', i);
    r.terminated = eol != std::string_view::npos;
    pos_ = r.terminated ? eol + 1 : t.size();
    r.fields.resize(used);
    r.columns.resize(used);
    r.end_line = line_;
    if (used == 0) continue;  // only blanks before a comment
    return true;
  }
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_blank(s.back())) s.remove_suffix(1);
  return s;
}

bool parse_number(std::string_view field, double& out) {
  if (field.empty()) return false;
  if (field.front() == '+') {  // from_chars rejects a leading '+'
    field.remove_prefix(1);
    if (field.empty() || field.front() == '-') return false;
  }
  const auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), out);
  return ec == std::errc{} && end == field.data() + field.size();
}

bool parse_finite(std::string_view field, double& out) {
  double v = 0.0;
  if (!parse_number(field, v) || !std::isfinite(v)) return false;
  out = v;
  return true;
}

bool parse_u64(std::string_view field, std::uint64_t& out) {
  if (field.empty()) return false;
  if (field.front() == '+') field.remove_prefix(1);
  if (field.empty() || field.front() == '-' || field.front() == '+') return false;
  const auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), out);
  return ec == std::errc{} && end == field.data() + field.size();
}

std::string format_number(double v, int significant) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*g", significant, v);
  return buf;
}

void CsvWriter::separate() {
  if (!first_) out_.push_back(sep_);
  first_ = false;
}

CsvWriter& CsvWriter::field(std::string_view text) {
  separate();
  out_ += csv_field(text, sep_);
  return *this;
}

namespace {

template <typename T, typename... Args>
void append_chars(std::string& out, T v, Args... args) {
  if constexpr (std::is_floating_point_v<T>) {
    if (std::isnan(v)) {  // "nan", never "-nan"
      out += "nan";
      return;
    }
  }
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, args...);
  out.append(buf, r.ptr);
}

}  // namespace

CsvWriter& CsvWriter::number(double v) {
  separate();
  append_chars(out_, v);
  return *this;
}

CsvWriter& CsvWriter::number(float v) {
  separate();
  append_chars(out_, v);
  return *this;
}

CsvWriter& CsvWriter::number(double v, int significant) {
  separate();
  append_chars(out_, v, std::chars_format::general, significant);
  return *this;
}

CsvWriter& CsvWriter::fixed(double v, int decimals) {
  separate();
  append_chars(out_, v, std::chars_format::fixed, decimals);
  return *this;
}

CsvWriter& CsvWriter::integer(std::uint64_t v) {
  separate();
  append_chars(out_, v);
  return *this;
}

CsvWriter& CsvWriter::integer(std::int64_t v) {
  separate();
  append_chars(out_, v);
  return *this;
}

void CsvWriter::end_row() {
  out_.push_back('\n');
  first_ = true;
}

std::string csv_field(std::string_view text, char separator) {
  const bool plain = text.find_first_of(std::string{separator} + "\"#\n\r") == std::string_view::npos &&
                     (text.empty() || (!is_blank(text.front()) && !is_blank(text.back())));
  if (plain) return std::string(text);
  std::string out = "\"";
  for (const char ch : text) {
    if (ch == '"') out += '"';
    out += ch;
  }
  out += '"';
  return out;
}

}  // namespace smc::io
