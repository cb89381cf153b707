// Where a byte stands in a text file, for messages that must name the line and column.
#ifndef SOILBIN_CORE_TEXT_POSITION_H_
#define SOILBIN_CORE_TEXT_POSITION_H_

#include <cstddef>
#include <string>
#include <string_view>

namespace soilbin {

// "LINE:COLUMN" (both 1-based, the column counted in bytes) of byte `offset` of `text`.
std::string LineColumnAt(std::string_view text, std::size_t offset);

// ":LINE:COLUMN" of the first occurrence in `text` of the token that `message` quotes between
// single quotes, "" when it quotes none or `text` does not hold it. For errors that carry the
// offending token but no position, e.g. nlohmann::json's out_of_range.406 "number overflow
// parsing '1e999'".
std::string WhereQuotedTokenIs(std::string_view text, std::string_view message);

}  // namespace soilbin

#endif  // SOILBIN_CORE_TEXT_POSITION_H_
