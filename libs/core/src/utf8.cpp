// UTF-8 validation of text inputs (utf8.h).
#include "soilbin/core/utf8.h"

#include <algorithm>
#include <cstdio>
#include <string>

namespace soilbin {

Status CheckUtf8(std::string_view text, std::string_view source) {
  const auto* b = reinterpret_cast<const unsigned char*>(text.data());
  const std::size_t n = text.size();
  std::size_t i = 0;
  while (i < n) {
    const unsigned char c = b[i];
    // The length of the sequence `c` starts and the range its second byte must lie in (which
    // rules out overlong forms, surrogates and code points past U+10FFFF).
    std::size_t len = 1;
    unsigned char lo = 0x80, hi = 0xBF;
    if (c > 0 && c < 0x80) {
      ++i;
      continue;
    } else if (c == 0) {
      len = 0;  // No text holds one; YAML readers take it for UTF-16 or UTF-32.
    } else if (c >= 0xC2 && c <= 0xDF) {
      len = 2;
    } else if (c >= 0xE0 && c <= 0xEF) {
      len = 3;
      if (c == 0xE0) lo = 0xA0;
      if (c == 0xED) hi = 0x9F;
    } else if (c >= 0xF0 && c <= 0xF4) {
      len = 4;
      if (c == 0xF0) lo = 0x90;
      if (c == 0xF4) hi = 0x8F;
    } else {
      len = 0;
    }
    bool ok = len > 0 && i + len <= n;
    for (std::size_t k = 1; ok && k < len; ++k) {
      const unsigned char d = b[i + k];
      ok = k == 1 ? (d >= lo && d <= hi) : (d >= 0x80 && d <= 0xBF);
    }
    if (!ok) {
      const std::size_t line_start = text.rfind('\n', i == 0 ? 0 : i - 1);
      const std::size_t line =
          1 + static_cast<std::size_t>(std::count(text.begin(), text.begin() + i, '\n'));
      const std::size_t column =
          line_start == std::string_view::npos || i == 0 ? i + 1 : i - line_start;
      char hex[8];
      std::snprintf(hex, sizeof hex, "0x%02X", c);
      return ParseError(
          std::string(source) + ":" + std::to_string(line) + ":" + std::to_string(column) + ": " +
          (c == 0 ? std::string("a NUL byte") : "invalid UTF-8 (byte " + std::string(hex) + ")") +
          ": expected UTF-8 text (a binary file, or saved in another encoding?)");
    }
    i += len;
  }
  return Status::Ok();
}

}  // namespace soilbin
