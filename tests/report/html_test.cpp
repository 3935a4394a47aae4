// Markdown to a self-contained HTML page: the tables, headings, lists and code keep their text;
// images become the resolver's HTML; nothing refers outside the page.
#include "gleanmer/report/html.h"

#include <gtest/gtest.h>

#include <string>

namespace gleanmer::report {
namespace {

TEST(Html, TablesHeadingsListsAndCode) {
  const std::string md =
      "# Run report: room\n\ngleanmer-vp 0.1.0 · a & b\n\n## Throughput\n\n"
      "| | Map construction | Map query |\n|---|---|---|\n"
      "| Throughput | 331.0 fps | 1320K cps |\n| **chip** | **3.750** | - |\n\n"
      "Power is the chip's <power>.\n\n- one\n- two `x`\n\n```json\n{\"a\": \"<b>\"}\n```\n";
  const std::string html = markdownToHtml(md, nullptr);
  EXPECT_NE(html.find("<h1>Run report: room</h1>"), std::string::npos) << html;
  EXPECT_NE(html.find("<p>gleanmer-vp 0.1.0 · a &amp; b</p>"), std::string::npos) << html;
  EXPECT_NE(html.find("<th>Map construction</th>"), std::string::npos) << html;
  EXPECT_NE(html.find("<td>Throughput</td><td class=\"num\">331.0 fps</td>"), std::string::npos)
      << html;
  EXPECT_NE(html.find("<td><strong>chip</strong></td><td class=\"num\"><strong>3.750</strong>"),
            std::string::npos)
      << html;
  EXPECT_NE(html.find("<p>Power is the chip's &lt;power&gt;.</p>"), std::string::npos) << html;
  EXPECT_NE(html.find("<li>two <code>x</code></li>"), std::string::npos) << html;
  EXPECT_NE(html.find("<pre><code class=\"language-json\">{&quot;a&quot;: &quot;&lt;b&gt;&quot;}\n"
                      "</code></pre>"),
            std::string::npos)
      << html;
  EXPECT_EQ(html.find("<table>"), html.rfind("<table>"));  // one table
}

TEST(Html, SectionsAreListedUnderTheTitle) {
  const std::string html =
      markdownToHtml("# T\n\n## One\n\n## Two & more\n\n### sub\n\n## Three\n", nullptr);
  EXPECT_NE(html.find("<h1>T</h1>\n<nav class=\"contents\"><a href=\"#s1\">One</a> <a "
                      "href=\"#s2\">Two &amp; more</a> <a href=\"#s3\">Three</a></nav>\n"),
            std::string::npos)
      << html;
  EXPECT_NE(html.find("<h2 id=\"s2\">Two &amp; more</h2>"), std::string::npos);
  EXPECT_EQ(markdownToHtml("# T\n\n## Only\n", nullptr).find("<nav"), std::string::npos);
}

TEST(Html, ImagesComeFromTheResolverOrAreNamedMissing) {
  const std::string md = "![power per engine](power.svg)\n![cut](cut.png)\n";
  const std::string html = markdownToHtml(md, [](const std::string& src, const std::string&) {
    return src == "power.svg" ? std::string("<svg xmlns=\"http://www.w3.org/2000/svg\"></svg>")
                              : std::string();
  });
  EXPECT_NE(html.find("<figure>\n<svg xmlns"), std::string::npos) << html;
  EXPECT_NE(html.find("<figcaption>power per engine</figcaption>"), std::string::npos);
  EXPECT_NE(html.find("(picture cut.png not available)"), std::string::npos) << html;
}

TEST(Html, PageIsSelfContained) {
  const std::string page = htmlPage("T & co", "<p>x</p>\n");
  EXPECT_EQ(page.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_NE(page.find("<title>T &amp; co</title>"), std::string::npos);
  EXPECT_NE(page.find("<style>"), std::string::npos);
  EXPECT_EQ(page.find("<script"), std::string::npos);
  EXPECT_EQ(page.find("http"), std::string::npos);  // no link, no fetch
  EXPECT_EQ(page.find("<link"), std::string::npos);
}

TEST(Html, Base64AndPngDataUri) {
  EXPECT_EQ(base64(""), "");
  EXPECT_EQ(base64("f"), "Zg==");
  EXPECT_EQ(base64("fo"), "Zm8=");
  EXPECT_EQ(base64("foo"), "Zm9v");
  EXPECT_EQ(base64(std::string("\x89PNG", 4)), "iVBORw==");
  EXPECT_EQ(pngImage("foo", "a\"b"), "<img alt=\"a&quot;b\" src=\"data:image/png;base64,Zm9v\">");
}

}  // namespace
}  // namespace gleanmer::report
