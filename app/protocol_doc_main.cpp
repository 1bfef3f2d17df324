// smc-protocol-doc: the generated tables of docs/protocol.md, from the interface description
// (hardware/protocol/message_list.h, idl.h) and control/'s parameter tables, so document and code
// cannot drift.
//
//   smc-protocol-doc               prints every generated section, with its markers
//   smc-protocol-doc --check FILE  compares them with FILE's marked sections: exit 0 when equal, else
//                                  1 with a diff and the command that regenerates them
//   smc-protocol-doc --write FILE  replaces FILE's marked sections (exit 1 if a marker is missing)
// A section is the lines between "<!-- generated: NAME ... -->" and "<!-- end generated: NAME -->".
#include <array>
#include <charconv>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <vector>

#include "control/controller_params.h"
#include "control/reference.h"
#include "hardware/protocol/idl.h"
#include "hardware/protocol/params.h"
#include "hardware/protocol/schema.h"

namespace {

using namespace smc::protocol;

// ---- wire types of the fields (by the member's C++ type) ----

struct WireText {
  std::string text;   ///< e.g. "u16 decimation", "u8 table, u16 row"
  std::size_t bytes;  ///< fixed bytes
  bool variable;      ///< a str: + n bytes
};

template <typename T>
WireText wire_of(const char* name) {
  const std::string n = name;
  if constexpr (std::is_enum_v<T>) {
    return {"u8 " + n + " (`" + EnumInfo<T>::name + "`)", 1, false};
  } else if constexpr (std::is_same_v<T, ParamId>) {
    return {"u8 table, u16 row", 3, false};
  } else if constexpr (std::is_same_v<T, std::uint8_t>) {
    return {"u8 " + n, 1, false};
  } else if constexpr (std::is_same_v<T, std::uint16_t>) {
    return {"u16 " + n, 2, false};
  } else if constexpr (std::is_same_v<T, std::uint32_t>) {
    return {"u32 " + n, 4, false};
  } else if constexpr (std::is_same_v<T, std::uint64_t>) {
    return {"u64 " + n, 8, false};
  } else if constexpr (std::is_same_v<T, float>) {
    return {"f32 " + n, 4, false};
  } else if constexpr (std::is_same_v<T, double>) {
    return {"f64 " + n, 8, false};
  } else if constexpr (requires { T::kMaxSize; }) {  // FixedString<N>
    return {"str " + n + " (0.." + std::to_string(T::kMaxSize) + ")", 1, true};
  } else {  // std::array<std::uint8_t, N>
    static_assert(std::is_same_v<typename T::value_type, std::uint8_t>);
    return {std::to_string(std::tuple_size_v<T>) + " bytes " + n, std::tuple_size_v<T>, false};
  }
}

const char* sender_text(Sender s) {
  switch (s) {
    case Sender::host:
      return "H→T";
    case Sender::target:
      return "T→H";
    case Sender::both:
      return "both";
  }
  return "?";
}

template <typename M>
std::string payload_of(std::size_t& fixed, bool& variable) {
  std::string out;
  fixed = 0;
  variable = false;
  const auto one = [&](const auto& fd) {
    using T = std::remove_cvref_t<decltype(std::declval<M>().*(fd.member))>;
    const WireText w = wire_of<T>(fd.name);
    if (!out.empty()) out += ", ";
    out += w.text;
    if (fd.unit[0] != '\0') out += std::string(" [") + fd.unit + "]";
    fixed += w.bytes;
    variable = variable || w.variable;
  };
  std::apply([&](const auto&... f) { (one(f), ...); }, Layout<M>::fields);
  if (Layout<M>::tail[0] != '\0') {
    if (!out.empty()) out += ", ";
    out += Layout<M>::tail;
  }
  return out.empty() ? "empty" : out;
}

std::string messages_section() {
  std::ostringstream o;
  o << "| Type | Name | Dir | Payload, in order (bytes) | Rules (else malformed) | Answer |\n";
  o << "|---|---|---|---|---|---|\n";
  for_each_message([&](auto tag) {
    using M = typename decltype(tag)::type;
    std::size_t fixed = 0;
    bool variable = false;
    const std::string payload = payload_of<M>(fixed, variable);
    std::string size = std::to_string(fixed);
    if (Layout<M>::tail[0] != '\0') {
      // A default message that encodes has its exact size (SET_REFERENCE); else "fixed + the tail".
      std::array<std::uint8_t, kMaxFrameSize> buf{};
      const std::size_t n = encode_message(M{}, buf);
      size = n != 0 ? std::to_string(n - kFrameOverhead) : size + " + tail";
    } else if (variable) {
      size += " + n";
    }
    char type[8];
    std::snprintf(type, sizeof type, "0x%02X", static_cast<unsigned>(MessageTraits<M>::type));
    const MessageInfo* info = nullptr;
    for (const auto& m : kMessages)
      if (m.type == MessageTraits<M>::type) info = &m;
    o << "| " << type << " | " << info->name << " | " << sender_text(info->sender) << " | " << payload << " ("
      << size << ") | " << (Layout<M>::rule[0] != '\0' ? Layout<M>::rule : "—") << " | "
      << (info->answer[0] != '\0' ? info->answer : "—") << " |\n";
  });
  return o.str();
}

template <typename E>
std::string enum_values() {
  std::string out;
  for (std::size_t i = 0; i < EnumInfo<E>::count; ++i)
    out += (i ? ", " : "") + std::to_string(i) + " " + EnumInfo<E>::values[i];
  return out;
}

std::string enums_section() {
  std::ostringstream o;
  o << "| Enum (u8) | Values (any other byte: malformed) |\n|---|---|\n";
  o << "| `Role` | " << enum_values<Role>() << " |\n";
  o << "| `ParamTable` | ";
  for (std::size_t t = 0, n = 0; t < kParamTableCount; ++t)
    if (param_table_size(static_cast<ParamTable>(t)) != 0)  // an unassigned id is no table
      o << (n++ ? ", " : "") << t << " " << param_table_name(static_cast<ParamTable>(t));
  o << " (any byte travels: an unknown one is answered `unknown_table`) |\n";
  o << "| `ParamStatus` | " << enum_values<ParamStatus>() << " |\n";
  o << "| `ControllerKind` | 0.." << EnumInfo<smc::control::ControllerKind>::count - 1
    << ", the index in *Controller kinds* |\n";
  o << "| `RunMode` | " << enum_values<RunMode>() << " |\n";
  o << "| `TargetState` | " << enum_values<TargetState>() << " |\n";
  o << "| `FaultCode` | " << enum_values<FaultCode>() << " |\n";
  o << "| `CommandResult` | " << enum_values<CommandResult>() << " |\n";
  o << "| `AuthVerdict` | " << enum_values<AuthVerdict>() << " |\n";
  o << "| `CaptureEdge` | " << enum_values<CaptureEdge>() << " |\n";
  o << "| `CaptureMode` | " << enum_values<CaptureMode>() << " |\n";
  o << "| `CaptureAction` | " << enum_values<CaptureAction>() << " |\n";
  o << "| `CaptureState` | " << enum_values<CaptureState>() << " |\n";
  o << "| `CaptureCause` | " << enum_values<CaptureCause>() << " |\n";
  return o.str();
}

// Shortest text that reads back as the same binary64 (strtod), "inf" / "-inf" for infinities.
std::string number(double v) {
  std::array<char, 64> buf{};
  const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return std::string(buf.data(), r.ptr);
}

std::string params_section() {
  std::ostringstream o;
  for (std::size_t t = 0; t < kParamTableCount; ++t) {
    const auto table = static_cast<ParamTable>(t);
    const std::size_t rows = param_table_size(table);
    if (rows == 0) continue;  // an unassigned id
    o << (t ? "\n" : "") << "**Table " << t << " `" << param_table_name(table) << "`** (section byte " << t
      << ", " << rows << " rows):\n\n";
    o << "| row | key | unit | min | max | min incl. | max incl. | integer | default | values |\n";
    o << "|---:|---|---|---:|---:|---|---|---|---:|---|\n";
    for (std::size_t r = 0; r < rows; ++r) {
      const smc::control::ParamSpec& s = *param_spec({table, static_cast<std::uint16_t>(r)});
      const auto yn = [](bool b) { return b ? "yes" : "no"; };
      o << "| " << r << " | `" << s.key << "` | `" << s.unit << "` | " << number(s.min_value) << " | "
        << number(s.max_value) << " | " << yn(s.min_inclusive) << " | " << yn(s.max_inclusive) << " | "
        << yn(s.integer) << " | " << number(s.default_value) << " | ";
      // An enumeration row travels as its index; the names are what files and the CLI write.
      if (s.names) {
        for (std::size_t k = 0; k < s.names->count; ++k)
          o << (k ? ", " : "") << k << " `" << s.names->names[k] << "`";
      } else {
        o << "—";
      }
      o << " |\n";
    }
  }
  return o.str();
}

std::string kinds_section() {
  std::ostringstream o;
  o << "**Controller kinds** (section 0x80, " << smc::control::kControllerCount
    << " names; SELECT_CONTROLLER's `kind` and STATUS's `controller` are the index):\n\n";
  o << "| index | name |\n|---:|---|\n";
  for (std::size_t i = 0; i < smc::control::kControllerCount; ++i)
    o << "| " << i << " | `" << smc::control::controller_name(smc::control::kAllControllerKinds[i])
      << "` |\n";
  o << "\n**Reference kinds** (section 0x81, " << smc::control::kReferenceKindCount
    << " names; the reference row `ref_kind` holds the index):\n\n";
  o << "| index | name |\n|---:|---|\n";
  for (std::size_t i = 0; i < smc::control::kReferenceKindCount; ++i)
    o << "| " << i << " | `" << smc::control::reference_kind_name(static_cast<smc::control::ReferenceKind>(i))
      << "` |\n";
  char hash[16];
  std::snprintf(hash, sizeof hash, "0x%08X", static_cast<unsigned>(schema_hash()));
  o << "\nThe schema hash of these tables (the recipe below): `" << hash << "`.\n";
  return o.str();
}

struct Section {
  const char* name;
  std::string (*make)();
};
constexpr Section kSections[] = {
    {"messages", messages_section},
    {"enums", enums_section},
    {"params", params_section},
    {"kinds", kinds_section},
};

std::string begin_marker(const char* name) {
  return std::string("<!-- generated: ") + name +
         " (smc-protocol-doc --write docs/protocol.md; do not edit) -->";
}
std::string end_marker(const char* name) {
  return std::string("<!-- end generated: ") + name + " -->";
}

std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// A line diff (longest common subsequence; the sections are short).
void print_diff(const std::vector<std::string>& a, const std::vector<std::string>& b) {
  std::vector<std::vector<int>> l(a.size() + 1, std::vector<int>(b.size() + 1, 0));
  for (std::size_t i = a.size(); i-- > 0;)
    for (std::size_t j = b.size(); j-- > 0;)
      l[i][j] = a[i] == b[j] ? l[i + 1][j + 1] + 1 : std::max(l[i + 1][j], l[i][j + 1]);
  std::size_t i = 0, j = 0;
  while (i < a.size() || j < b.size()) {
    if (i < a.size() && j < b.size() && a[i] == b[j]) {
      ++i, ++j;
    } else if (i < a.size() && (j == b.size() || l[i + 1][j] >= l[i][j + 1])) {
      std::cerr << "- " << a[i++] << "\n";
    } else {
      std::cerr << "+ " << b[j++] << "\n";
    }
  }
}

int run(const std::string& mode, const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    std::cerr << "smc-protocol-doc: cannot read " << path << "\n";
    return 2;
  }
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  std::vector<std::string> out;
  bool same = true;
  for (const Section& s : kSections) {
    std::size_t begin = lines.size(), end = lines.size();
    for (std::size_t i = 0; i < lines.size(); ++i) {
      if (lines[i].rfind(std::string("<!-- generated: ") + s.name + " ", 0) == 0) begin = i;
      if (begin < lines.size() && i > begin && lines[i] == end_marker(s.name)) {
        end = i;
        break;
      }
    }
    if (end == lines.size()) {
      std::cerr << "smc-protocol-doc: " << path << " has no section \"" << s.name << "\" (lines "
                << begin_marker(s.name) << " ... " << end_marker(s.name) << ")\n";
      return 1;
    }
    const std::vector<std::string> have(lines.begin() + static_cast<std::ptrdiff_t>(begin) + 1,
                                        lines.begin() + static_cast<std::ptrdiff_t>(end));
    const std::vector<std::string> want = split_lines(s.make());
    if (have != want) {
      same = false;
      if (mode == "--check") {
        std::cerr << "smc-protocol-doc: section \"" << s.name << "\" of " << path
                  << " differs from the code (- document, + generated):\n";
        print_diff(have, want);
      }
    }
    lines[begin] = begin_marker(s.name);
    lines.erase(lines.begin() + static_cast<std::ptrdiff_t>(begin) + 1,
                lines.begin() + static_cast<std::ptrdiff_t>(end));
    lines.insert(lines.begin() + static_cast<std::ptrdiff_t>(begin) + 1, want.begin(), want.end());
  }
  if (mode == "--check") {
    if (!same) std::cerr << "regenerate: build/release/app/smc-protocol-doc --write docs/protocol.md\n";
    return same ? 0 : 1;
  }
  std::ofstream o(path, std::ios::trunc);
  for (const auto& line : lines) o << line << "\n";
  if (!o) {
    std::cerr << "smc-protocol-doc: cannot write " << path << "\n";
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string mode = argc > 1 ? argv[1] : "";
  if (argc == 1) {
    for (const Section& s : kSections)
      std::cout << begin_marker(s.name) << "\n" << s.make() << end_marker(s.name) << "\n\n";
    return 0;
  }
  if ((mode == "--check" || mode == "--write") && argc == 3) return run(mode, argv[2]);
  std::cerr << "usage: smc-protocol-doc [--check FILE | --write FILE]\n";
  return 2;
}
