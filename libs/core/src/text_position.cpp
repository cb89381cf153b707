#include "soilbin/core/text_position.h"

namespace soilbin {

std::string LineColumnAt(std::string_view text, std::size_t offset) {
  int line = 1, column = 1;
  for (std::size_t i = 0; i < offset && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return std::to_string(line) + ":" + std::to_string(column);
}

std::string WhereQuotedTokenIs(std::string_view text, std::string_view message) {
  const auto open = message.find('\'');
  if (open == std::string_view::npos) return "";
  const auto close = message.find('\'', open + 1);
  if (close == std::string_view::npos || close == open + 1) return "";
  const auto at = text.find(message.substr(open + 1, close - open - 1));
  if (at == std::string_view::npos) return "";
  return ":" + LineColumnAt(text, at);
}

}  // namespace soilbin
