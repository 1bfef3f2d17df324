#include "app/sample_table.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <initializer_list>
#include <iostream>
#include <sstream>
#include <string_view>

#include "io/csv.h"

namespace smc::app {
namespace {

constexpr std::uintmax_t kMaxInputBytes = std::uintmax_t{4} << 30;

// The parts joined (appending avoids GCC 12's false -Wrestrict on chains of operator+).
std::string cat(std::initializer_list<std::string_view> parts) {
  std::string s;
  for (const auto p : parts) s.append(p);
  return s;
}

// "i_qse_ref [A]" -> {"i_qse_ref", "A"}; the unit is what follows the last " [".
TableColumn split_header(std::string_view cell) {
  cell = io::trim(cell);
  const auto at = cell.rfind(" [");
  if (at == std::string_view::npos || cell.back() != ']') return {std::string(cell), {}};
  return {std::string(cell.substr(0, at)), std::string(cell.substr(at + 2, cell.size() - at - 3))};
}

}  // namespace

std::string TableColumn::key() const {
  if (unit.empty() || unit == "-") return name;
  std::string u;
  for (const char c : unit) {
    if (c == '/')
      u += "_per_";
    else if (c == ' ')
      u += '_';
    else
      u += c;
  }
  return name + "_" + u;
}

std::string read_sample_table(const std::string& input, const std::vector<std::string>& wanted,
                              const std::vector<std::string>& labels, SampleTable& out) {
  std::filesystem::path path(input);
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    path /= "samples.csv";
    if (!std::filesystem::exists(path, ec)) path = std::filesystem::path(input) / "recording.csv";
  }
  out.path = path;
  const auto size = std::filesystem::file_size(path, ec);
  const std::string name = path.string();
  if (ec) return cat({"cannot read '", name, "': ", ec.message()});
  if (size > kMaxInputBytes) return cat({"'", name, "' is larger than 4 GiB"});
  std::ifstream in(path, std::ios::binary);
  std::stringstream buf;
  buf << in.rdbuf();
  if (!in) return cat({"cannot read '", name, "'"});
  const std::string text = buf.str();
  io::CsvReader reader(text);
  io::CsvRecord rec;
  if (!reader.next(rec))
    return cat({name, ": ", reader.error() ? reader.error()->text() : std::string("no header")});
  out.header.clear();
  for (const auto& f : rec.fields) out.header.push_back(split_header(f));
  const std::size_t none = out.header.size();
  std::size_t t_col = none;
  std::vector<std::size_t> cols(wanted.size(), none);
  for (std::size_t i = 0; i < out.header.size(); ++i) {
    if (out.header[i].name == "t") t_col = i;
    for (std::size_t w = 0; w < wanted.size(); ++w)
      if (cols[w] == none && (out.header[i].name == wanted[w] || out.header[i].key() == wanted[w]))
        cols[w] = i;
  }
  if (t_col == none) return cat({name, ": no time column \"t [s]\" in the header"});
  for (std::size_t w = 0; w < wanted.size(); ++w) {
    if (cols[w] != none) continue;
    std::string e = labels[w];
    e += " '";
    e += wanted[w];
    e += "' is not a column of ";
    e += name;
    e += "; columns:";
    for (const auto& c : out.header) {
      e += ' ';
      e += c.key();
    }
    return e;
  }
  out.columns.clear();
  for (const std::size_t c : cols) out.columns.push_back(out.header[c]);
  out.t_s.clear();
  out.values.assign(wanted.size(), {});
  std::size_t widest = t_col;
  for (const std::size_t c : cols) widest = std::max(widest, c);
  std::vector<double> row(wanted.size());
  while (reader.next(rec)) {
    if (rec.fields.size() <= widest) {
      if (!rec.terminated) break;  // a last row cut short (a recording of a crashed run)
      return cat({name, ": line ", std::to_string(rec.line), " has ", std::to_string(rec.fields.size()),
                  " fields, the header ", std::to_string(out.header.size())});
    }
    double tv = 0;
    bool ok = io::parse_number(rec.fields[t_col], tv);
    std::size_t bad = t_col;
    for (std::size_t w = 0; ok && w < cols.size(); ++w)
      if (!io::parse_number(rec.fields[cols[w]], row[w])) {
        ok = false;
        bad = cols[w];
      }
    if (!ok) {
      if (!rec.terminated) break;
      return cat(
          {name, ": line ", std::to_string(rec.line), ": not a number in column ", std::to_string(bad + 1)});
    }
    if (!out.t_s.empty() && !(tv > out.t_s.back()))
      return cat({name, ": line ", std::to_string(rec.line), ": t = ", io::format_number(tv),
                  " s does not increase"});
    for (std::size_t w = 0; w < cols.size(); ++w)
      if (!std::isfinite(row[w]))
        return cat({name, ": line ", std::to_string(rec.line), ": ", out.columns[w].key(), " is not finite"});
    out.t_s.push_back(tv);
    for (std::size_t w = 0; w < cols.size(); ++w) out.values[w].push_back(row[w]);
  }
  if (reader.error()) return cat({name, ": ", reader.error()->text()});
  return "";
}

std::optional<model::Window> window_option(const std::string& name) {
  const auto window = model::parse_window(name);
  if (!window) {
    std::cerr << "error: --window '" << name << "' is not a window; use one of:";
    for (const char* n : model::kWindowNames) std::cerr << ' ' << n;
    std::cerr << "\n";
  }
  return window;
}

}  // namespace smc::app
