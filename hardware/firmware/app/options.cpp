#include "hardware/firmware/app/options.h"

#include <cstring>

namespace smc::fw {

namespace {

// The next space-separated word of *p (NUL-terminated in place), nullptr at the end.
char* next_word(char*& p) noexcept {
  while (*p == ' ') ++p;
  if (*p == '\0') return nullptr;
  char* word = p;
  while (*p != '\0' && *p != ' ') ++p;
  if (*p == ' ') *p++ = '\0';
  return word;
}

bool parse_u32(const char* text, std::uint32_t& value) noexcept {
  if (text == nullptr || *text == '\0') return false;
  std::uint64_t v = 0;
  for (; *text != '\0'; ++text) {
    if (*text < '0' || *text > '9') return false;
    v = v * 10 + static_cast<std::uint64_t>(*text - '0');
    if (v > 0xFFFFFFFFu) return false;
  }
  value = static_cast<std::uint32_t>(v);
  return true;
}

}  // namespace

const char* mode_name(Mode mode) noexcept {
  return mode == Mode::pil ? "pil" : "plant";
}

bool parse_options(char* cmdline, Options& options, const char*& error) noexcept {
  char* p = cmdline;
  if (p == nullptr || next_word(p) == nullptr) return true;  // no command line, or the program name only
  while (char* word = next_word(p)) {
    if (std::strcmp(word, "--mode") == 0) {
      const char* value = next_word(p);
      if (value != nullptr && std::strcmp(value, "plant") == 0) {
        options.mode = Mode::plant;
      } else if (value != nullptr && std::strcmp(value, "pil") == 0) {
        options.mode = Mode::pil;
      } else {
        error = "--mode takes plant or pil";
        return false;
      }
    } else if (std::strcmp(word, "--condition") == 0) {
      const char* value = next_word(p);
      const char* names[] = {"nominal", "inertia", "dcload"};
      bool found = false;
      for (std::uint32_t k = 0; k < 3 && value != nullptr; ++k)
        if (std::strcmp(value, names[k]) == 0) {
          options.condition = k;
          found = true;
        }
      if (!found) {
        error = "--condition takes nominal, inertia or dcload";
        return false;
      }
    } else if (std::strcmp(word, "--duration-ms") == 0) {
      std::uint32_t ms = 0;
      if (!parse_u32(next_word(p), ms) || ms == 0 || ms > 3600000) {
        error = "--duration-ms takes a whole number of milliseconds, 1 to 3600000";
        return false;
      }
      options.duration_s = static_cast<double>(ms) / 1000.0;
    } else if (std::strcmp(word, "--stats-ms") == 0) {
      if (!parse_u32(next_word(p), options.stats_ms)) {
        error = "--stats-ms takes a whole number of milliseconds";
        return false;
      }
    } else if (std::strcmp(word, "--fault-test") == 0) {
      options.fault_test = true;
    } else {
      error = word;
      return false;
    }
  }
  return true;
}

}  // namespace smc::fw
