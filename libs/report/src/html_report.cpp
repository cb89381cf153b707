#include "soilbin/report/html_report.h"

#include <fmt/format.h>

#include "soilbin/core/check.h"
#include "soilbin/core/strings.h"

namespace soilbin::report {

std::string HtmlEscape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out.push_back(c);
    }
  }
  return out;
}

std::string Base64Encode(std::string_view bytes) {
  static constexpr char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) |
                       (static_cast<unsigned char>(bytes[i + 1]) << 8) |
                       static_cast<unsigned char>(bytes[i + 2]);
    out.push_back(kAlphabet[(v >> 18) & 63]);
    out.push_back(kAlphabet[(v >> 12) & 63]);
    out.push_back(kAlphabet[(v >> 6) & 63]);
    out.push_back(kAlphabet[v & 63]);
  }
  const std::size_t rest = bytes.size() - i;
  if (rest > 0) {
    unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    if (rest == 2) v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    out.push_back(kAlphabet[(v >> 18) & 63]);
    out.push_back(kAlphabet[(v >> 12) & 63]);
    out.push_back(rest == 2 ? kAlphabet[(v >> 6) & 63] : '=');
    out.push_back('=');
  }
  return out;
}

namespace {

constexpr char kStyle[] = R"(
body{font-family:system-ui,-apple-system,"Segoe UI",Roboto,sans-serif;margin:2em auto;max-width:72em;
padding:0 1em;color:#222;line-height:1.45}
h1{border-bottom:2px solid #456;padding-bottom:.2em}h2{margin-top:2em;color:#345}
table{border-collapse:collapse;margin:1em 0;font-size:.92em}
th,td{border:1px solid #ccd;padding:.25em .6em}th{background:#eef1f5}
td.num{text-align:right;font-variant-numeric:tabular-nums}
td.bad{background:#fbe3e3}td.warn{background:#fff4d6}td.good{background:#e6f4e6}
caption{caption-side:top;text-align:left;font-weight:600;padding:.3em 0}
figure{margin:1.5em 0}figure svg{max-width:100%;height:auto}figcaption{font-size:.9em;color:#555}
.notice{border-left:4px solid #c80;background:#fff8e8;padding:.5em 1em;margin:1em 0}
nav ol{columns:2}dl.kv{display:grid;grid-template-columns:max-content auto;gap:.1em 1em}
dl.kv dt{font-weight:600}dl.kv dd{margin:0;font-family:monospace;word-break:break-all}
)";

bool LooksNumeric(std::string_view s) {
  s = Trim(s);
  if (s.empty()) return false;
  return ParseDouble(s).has_value();
}

}  // namespace

HtmlReport::HtmlReport(std::string title) : title_(std::move(title)) {}

void HtmlReport::AddHeading(int level, std::string_view text) {
  SOILBIN_CHECK(level == 2 || level == 3) << "heading level " << level;
  if (level == 2) {
    const std::string anchor = fmt::format("s{}", toc_.size() + 1);
    toc_.emplace_back(anchor, std::string(text));
    body_ += fmt::format("<h2 id=\"{}\">{}</h2>\n", anchor, HtmlEscape(text));
  } else {
    body_ += fmt::format("<h3>{}</h3>\n", HtmlEscape(text));
  }
}

void HtmlReport::AddParagraph(std::string_view text) {
  body_ += "<p>" + HtmlEscape(text) + "</p>\n";
}

void HtmlReport::AddTable(const std::vector<std::string>& header,
                          const std::vector<std::vector<Cell>>& rows, std::string_view caption) {
  body_ += "<table>\n";
  if (!caption.empty()) body_ += "<caption>" + HtmlEscape(caption) + "</caption>\n";
  body_ += "<thead><tr>";
  for (const auto& h : header) body_ += "<th>" + HtmlEscape(h) + "</th>";
  body_ += "</tr></thead>\n<tbody>\n";
  for (const auto& row : rows) {
    body_ += "<tr>";
    for (const auto& cell : row) {
      std::string cls = cell.css_class;
      if (LooksNumeric(cell.text)) cls = cls.empty() ? "num" : "num " + cls;
      body_ += cls.empty() ? "<td>" : "<td class=\"" + HtmlEscape(cls) + "\">";
      body_ += HtmlEscape(cell.text) + "</td>";
    }
    body_ += "</tr>\n";
  }
  body_ += "</tbody></table>\n";
}

void HtmlReport::AddDefinitionList(const std::vector<std::pair<std::string, std::string>>& items) {
  body_ += "<dl class=\"kv\">\n";
  for (const auto& [k, v] : items)
    body_ += "<dt>" + HtmlEscape(k) + "</dt><dd>" + HtmlEscape(v) + "</dd>\n";
  body_ += "</dl>\n";
}

void HtmlReport::AddSvg(std::string_view svg, std::string_view caption) {
  const auto start = svg.find("<svg");
  if (start != std::string_view::npos) svg.remove_prefix(start);
  ++figure_count_;
  body_ += "<figure>\n";
  body_ += std::string(svg);
  body_ += "\n";
  if (!caption.empty())
    body_ +=
        fmt::format("<figcaption>Figure {}. {}</figcaption>\n", figure_count_, HtmlEscape(caption));
  body_ += "</figure>\n";
}

void HtmlReport::AddImage(std::string_view bytes, std::string_view mime, std::string_view alt,
                          int width_px) {
  body_ += fmt::format("<img alt=\"{}\" src=\"data:{};base64,{}\"{}>\n", HtmlEscape(alt),
                       HtmlEscape(mime), Base64Encode(bytes),
                       width_px > 0 ? fmt::format(" width=\"{}\"", width_px) : "");
}

void HtmlReport::AddRawHtml(std::string_view html) { body_ += std::string(html) + "\n"; }

void HtmlReport::AddNotice(std::string_view text) {
  body_ += "<div class=\"notice\">" + HtmlEscape(text) + "</div>\n";
}

std::string HtmlReport::Render() const {
  std::string out = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  out += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
  out += "<title>" + HtmlEscape(title_) + "</title>\n<style>" + kStyle + "</style>\n</head>\n";
  out += "<body>\n<h1>" + HtmlEscape(title_) + "</h1>\n";
  if (toc_.size() > 1) {
    out += "<nav><ol>\n";
    for (const auto& [anchor, text] : toc_)
      out += fmt::format("<li><a href=\"#{}\">{}</a></li>\n", anchor, HtmlEscape(text));
    out += "</ol></nav>\n";
  }
  out += body_;
  out += "</body>\n</html>\n";
  return out;
}

}  // namespace soilbin::report
