#include "gleanmer/report/html.h"

#include <cctype>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "gleanmer/report/svg.h"

namespace gleanmer::report {

namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front())))
    s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back())))
    s.remove_suffix(1);
  return s;
}

// Replaces each pair of `marker` by <tag>...</tag>; an unpaired marker stays as it is.
std::string pairs(const std::string& s, const std::string& marker, const std::string& tag) {
  std::string out;
  std::size_t at = 0;
  for (;;) {
    const std::size_t a = s.find(marker, at);
    if (a == std::string::npos) break;
    const std::size_t b = s.find(marker, a + marker.size());
    if (b == std::string::npos) break;
    out += s.substr(at, a - at);
    out += "<" + tag + ">" + s.substr(a + marker.size(), b - a - marker.size()) + "</" + tag + ">";
    at = b + marker.size();
  }
  return out + s.substr(at);
}

std::string inlineHtml(std::string_view text) {
  return pairs(pairs(htmlEscape(std::string(text)), "**", "strong"), "`", "code");
}

std::vector<std::string> cells(std::string_view row) {
  row = trim(row);
  if (!row.empty() && row.front() == '|') row.remove_prefix(1);
  if (!row.empty() && row.back() == '|') row.remove_suffix(1);
  std::vector<std::string> out;
  std::size_t at = 0;
  for (;;) {
    const std::size_t bar = row.find('|', at);
    out.emplace_back(trim(row.substr(at, bar == std::string_view::npos ? row.npos : bar - at)));
    if (bar == std::string_view::npos) break;
    at = bar + 1;
  }
  return out;
}

bool isSeparator(std::string_view row) {
  row = trim(row);
  if (row.size() < 3 || row.front() != '|') return false;
  for (char c : row)
    if (c != '|' && c != '-' && c != ':' && c != ' ') return false;
  return true;
}

// Cells that start with a number (or a bold one) are right-aligned, so columns line up.
bool numeric(const std::string& cell) {
  std::string_view s = cell;
  if (s.rfind("**", 0) == 0) s.remove_prefix(2);
  if (!s.empty() && (s.front() == '+' || s.front() == '-')) s.remove_prefix(1);
  return !s.empty() && std::isdigit(static_cast<unsigned char>(s.front()));
}

bool imageLine(std::string_view line, std::string& alt, std::string& src) {
  line = trim(line);
  if (line.rfind("![", 0) != 0 || line.back() != ')') return false;
  const std::size_t close = line.find("](");
  if (close == std::string_view::npos) return false;
  alt = std::string(line.substr(2, close - 2));
  src = std::string(line.substr(close + 2, line.size() - close - 3));
  return true;
}

}  // namespace

std::string htmlEscape(const std::string& text) {
  return svgEscape(text);  // the same characters need escaping in both
}

std::string base64(const std::string& bytes) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16 |
                       static_cast<unsigned char>(bytes[i + 1]) << 8 |
                       static_cast<unsigned char>(bytes[i + 2]);
    out += k[v >> 18 & 63];
    out += k[v >> 12 & 63];
    out += k[v >> 6 & 63];
    out += k[v & 63];
  }
  if (i + 1 == bytes.size()) {
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    out += k[v >> 18 & 63];
    out += k[v >> 12 & 63];
    out += "==";
  } else if (i + 2 == bytes.size()) {
    const unsigned v =
        static_cast<unsigned char>(bytes[i]) << 16 | static_cast<unsigned char>(bytes[i + 1]) << 8;
    out += k[v >> 18 & 63];
    out += k[v >> 12 & 63];
    out += k[v >> 6 & 63];
    out += '=';
  }
  return out;
}

std::string pngImage(const std::string& png_bytes, const std::string& alt) {
  return "<img alt=\"" + htmlEscape(alt) + "\" src=\"data:image/png;base64," + base64(png_bytes) +
         "\">";
}

std::string figure(const std::string& picture_html, const std::string& caption) {
  return "<figure>\n" + picture_html +
         (picture_html.empty() || picture_html.back() == '\n' ? "" : "\n") + "<figcaption>" +
         htmlEscape(caption) + "</figcaption>\n</figure>\n";
}

std::string markdownToHtml(const std::string& markdown, const ImageResolver& images) {
  std::vector<std::string> lines;
  {
    std::istringstream in(markdown);
    for (std::string l; std::getline(in, l);)
      lines.push_back(l);
  }
  std::ostringstream out;
  std::vector<std::string> paragraph;
  std::vector<std::pair<std::string, std::string>> contents;  // id, text of each "##" section
  auto flush = [&] {
    if (paragraph.empty()) return;
    std::string text;
    for (const std::string& p : paragraph) {
      if (!text.empty()) text += ' ';
      text.append(trim(p));
    }
    out << "<p>" << inlineHtml(text) << "</p>\n";
    paragraph.clear();
  };
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string& line = lines[i];
    const std::string_view t = trim(line);
    std::string alt, src;
    if (t.empty()) {
      flush();
    } else if (t.rfind("```", 0) == 0) {
      flush();
      const std::string lang(trim(t.substr(3)));
      out << "<pre><code" << (lang.empty() ? "" : " class=\"language-" + htmlEscape(lang) + "\"")
          << ">";
      for (++i; i < lines.size() && trim(lines[i]).rfind("```", 0) != 0; ++i)
        out << htmlEscape(lines[i]) << "\n";
      out << "</code></pre>\n";
    } else if (t.front() == '#') {
      flush();
      std::size_t level = 0;
      while (level < t.size() && t[level] == '#')
        ++level;
      level = std::min<std::size_t>(level, 6);
      const std::string text(trim(t.substr(level)));
      if (level == 2) {
        const std::string id = "s" + std::to_string(contents.size() + 1);
        contents.emplace_back(id, text);
        out << "<h2 id=\"" << id << "\">" << inlineHtml(text) << "</h2>\n";
      } else {
        out << "<h" << level << ">" << inlineHtml(text) << "</h" << level << ">\n";
      }
    } else if (t.front() == '|' && i + 1 < lines.size() && isSeparator(lines[i + 1])) {
      flush();
      out << "<table>\n<thead><tr>";
      for (const std::string& c : cells(t))
        out << "<th>" << inlineHtml(c) << "</th>";
      out << "</tr></thead>\n<tbody>\n";
      for (i += 2; i < lines.size() && trim(lines[i]).rfind('|', 0) == 0; ++i) {
        out << "<tr>";
        for (const std::string& c : cells(lines[i]))
          out << (numeric(c) ? "<td class=\"num\">" : "<td>") << inlineHtml(c) << "</td>";
        out << "</tr>\n";
      }
      --i;
      out << "</tbody>\n</table>\n";
    } else if (t.rfind("- ", 0) == 0) {
      flush();
      out << "<ul>\n";
      for (; i < lines.size() && trim(lines[i]).rfind("- ", 0) == 0; ++i)
        out << "<li>" << inlineHtml(trim(lines[i]).substr(2)) << "</li>\n";
      --i;
      out << "</ul>\n";
    } else if (imageLine(t, alt, src)) {
      flush();
      const std::string picture = images ? images(src, alt) : std::string();
      out << figure(picture.empty()
                        ? "<p class=\"missing\">(picture " + htmlEscape(src) + " not available)</p>"
                        : picture,
                    alt);
    } else {
      paragraph.push_back(line);
    }
  }
  flush();
  // A list of the sections after the first heading (links within the page only).
  std::string html = out.str();
  if (contents.size() > 2) {
    std::string nav = "<nav class=\"contents\">";
    for (const auto& [id, text] : contents)
      nav += "<a href=\"#" + id + "\">" + inlineHtml(text) + "</a> ";
    nav.pop_back();
    nav += "</nav>\n";
    const std::size_t h1 = html.find("</h1>\n");
    html.insert(h1 == std::string::npos ? 0 : h1 + 6, nav);
  }
  return html;
}

std::string htmlPage(const std::string& title, const std::string& body) {
  std::ostringstream os;
  os << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
        "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>"
     << htmlEscape(title) << "</title>\n<style>\n"
     << "body { font-family: sans-serif; color: #222; max-width: 1200px; margin: 1.5em auto;\n"
        "  padding: 0 1em; line-height: 1.4; }\n"
        "h1 { font-size: 1.6em; border-bottom: 2px solid #1f77b4; padding-bottom: 0.2em; }\n"
        "h2 { font-size: 1.25em; margin-top: 1.6em; border-bottom: 1px solid #ddd; }\n"
        "h3 { font-size: 1.05em; }\n"
        "table { border-collapse: collapse; margin: 0.6em 0; font-size: 0.92em; }\n"
        "th, td { border: 1px solid #ccc; padding: 0.25em 0.6em; }\n"
        "th { background: #f0f4f8; text-align: left; }\n"
        "td.num { text-align: right; font-variant-numeric: tabular-nums; }\n"
        "tbody tr:nth-child(even) { background: #fafafa; }\n"
        "figure { margin: 1em 0; }\n"
        "figure svg, figure img { max-width: 100%; height: auto; border: 1px solid #eee; }\n"
        "figcaption { color: #555; font-size: 0.9em; }\n"
        "pre { background: #f6f8fa; padding: 0.8em; overflow: auto; font-size: 0.85em; }\n"
        ".missing { color: #a00; }\n"
        "nav.contents { font-size: 0.9em; margin: 0.5em 0 1em; }\n"
        "nav.contents a { margin-right: 0.9em; color: #1f77b4; text-decoration: none; }\n"
     << "</style>\n</head>\n<body>\n"
     << body << "</body>\n</html>\n";
  return os.str();
}

}  // namespace gleanmer::report
