// A self-contained HTML report: one file that opens offline in any browser, with its style sheet,
// its figures (inline SVG) and its thumbnails (PNG/JPEG as data: URIs) inside it, and nothing
// fetched from anywhere.
//
// The builder escapes every text it is given; only SVG and raw HTML added explicitly through
// AddSvg/AddRawHtml go in unescaped. Sections are numbered in the order they are added and a
// table of contents is generated from the level-2 headings.
#ifndef SOILBIN_REPORT_HTML_REPORT_H_
#define SOILBIN_REPORT_HTML_REPORT_H_

#include <string>
#include <string_view>
#include <vector>

namespace soilbin::report {

// Escapes &, <, >, " and ' for HTML text and attribute values.
std::string HtmlEscape(std::string_view text);

// RFC 4648 base64 (with padding), for data: URIs.
std::string Base64Encode(std::string_view bytes);

// A cell of a report table; `css_class` marks it, e.g. "bad" for a residual beyond 3 SE.
struct Cell {
  std::string text;
  std::string css_class;
  Cell(const char* t) : text(t) {}  // NOLINT: implicit, so rows read {"a", "b"}.
  Cell(std::string t, std::string c = "")
      : text(std::move(t)), css_class(std::move(c)) {}  // NOLINT
};

class HtmlReport {
 public:
  explicit HtmlReport(std::string title);

  void AddHeading(int level, std::string_view text);  // level 2 or 3 (1 is the title).
  void AddParagraph(std::string_view text);
  // `caption` is optional; numeric-looking cells are right-aligned.
  void AddTable(const std::vector<std::string>& header, const std::vector<std::vector<Cell>>& rows,
                std::string_view caption = "");
  // Key–value pairs (settings, provenance) as a compact two-column table.
  void AddDefinitionList(const std::vector<std::pair<std::string, std::string>>& items);
  // An SVG document (e.g. from the figure library); its XML prolog is stripped.
  void AddSvg(std::string_view svg, std::string_view caption = "");
  // An image as a data: URI; `mime` is "image/png" or "image/jpeg".
  void AddImage(std::string_view bytes, std::string_view mime, std::string_view alt,
                int width_px = 0);
  void AddRawHtml(std::string_view html);
  // A warning box (failed runs, unmatched conditions).
  void AddNotice(std::string_view text);

  std::string Render() const;

 private:
  std::string title_;
  std::vector<std::pair<std::string, std::string>> toc_;  // (anchor, heading)
  std::string body_;
  int figure_count_ = 0;
};

}  // namespace soilbin::report

#endif  // SOILBIN_REPORT_HTML_REPORT_H_
