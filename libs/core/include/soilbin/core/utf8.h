// UTF-8 validation of the text formats that must be Unicode.
#ifndef SOILBIN_CORE_UTF8_H_
#define SOILBIN_CORE_UTF8_H_

#include <string_view>

#include "soilbin/core/status.h"

namespace soilbin {

// Ok when all of `text` is well-formed UTF-8 (no overlong forms, surrogates or code points past
// U+10FFFF) without NUL bytes; otherwise a parse error "SOURCE:LINE:COLUMN: invalid UTF-8 (byte
// 0xB5) ..." (or "a NUL byte") at the first bad byte (column in bytes). For text formats that
// must be Unicode (YAML): a file saved in Latin-1 or cp1252 is refused by name instead of
// carrying bytes that no JSON writer takes (nlohmann::json::dump throws on them), and a NUL,
// which makes yaml-cpp decode the stream as UTF-16/32 and hand back invalid UTF-8, is refused
// too.
Status CheckUtf8(std::string_view text, std::string_view source);

}  // namespace soilbin

#endif  // SOILBIN_CORE_UTF8_H_
