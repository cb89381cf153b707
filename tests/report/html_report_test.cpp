#include "soilbin/report/html_report.h"

#include <gtest/gtest.h>

namespace soilbin::report {
namespace {

TEST(Base64Test, Rfc4648Vectors) {
  EXPECT_EQ(Base64Encode(""), "");
  EXPECT_EQ(Base64Encode("f"), "Zg==");
  EXPECT_EQ(Base64Encode("fo"), "Zm8=");
  EXPECT_EQ(Base64Encode("foo"), "Zm9v");
  EXPECT_EQ(Base64Encode("foob"), "Zm9vYg==");
  EXPECT_EQ(Base64Encode("fooba"), "Zm9vYmE=");
  EXPECT_EQ(Base64Encode("foobar"), "Zm9vYmFy");
  EXPECT_EQ(Base64Encode(std::string("\xff\x00\x10", 3)), "/wAQ");
}

TEST(HtmlReportTest, EscapesEveryText) {
  HtmlReport r("Session <A&B>");
  r.AddHeading(2, "x < y");
  r.AddParagraph("\"quoted\" & 'single'");
  r.AddTable({"<h>"}, {{Cell("<script>alert(1)</script>")}});
  const std::string html = r.Render();
  EXPECT_EQ(html.find("<script>"), std::string::npos);
  EXPECT_NE(html.find("<title>Session &lt;A&amp;B&gt;</title>"), std::string::npos);
  EXPECT_NE(html.find("&quot;quoted&quot; &amp; &#39;single&#39;"), std::string::npos);
  EXPECT_NE(html.find("&lt;script&gt;alert(1)&lt;/script&gt;"), std::string::npos);
}

TEST(HtmlReportTest, SelfContainedWithFiguresTablesAndToc) {
  HtmlReport r("Validation");
  r.AddHeading(2, "Draft");
  r.AddTable({"speed", "draft"}, {{"350", Cell("110.9", "bad")}}, "Table 1");
  r.AddHeading(2, "Rupture");
  r.AddSvg("<?xml version=\"1.0\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\"><rect/></svg>",
           "Parity plot");
  r.AddImage("foo", "image/png", "thumb", 120);
  const std::string html = r.Render();
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_EQ(html.find("<?xml"), std::string::npos);  // The SVG prolog is stripped.
  EXPECT_NE(html.find("<figure>\n<svg"), std::string::npos);
  EXPECT_NE(html.find("Figure 1. Parity plot"), std::string::npos);
  EXPECT_NE(html.find("<td class=\"num bad\">110.9</td>"), std::string::npos);
  EXPECT_NE(html.find("<a href=\"#s2\">Rupture</a>"), std::string::npos);
  EXPECT_NE(html.find("src=\"data:image/png;base64,Zm9v\" width=\"120\""), std::string::npos);
  // Nothing is fetched from elsewhere.
  EXPECT_EQ(html.find("http://", html.find("</svg>")), std::string::npos);
  EXPECT_EQ(html.find("https://"), std::string::npos);
}

}  // namespace
}  // namespace soilbin::report
