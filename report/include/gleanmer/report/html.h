#pragma once
// Self-contained HTML pages from the Markdown the tools already write (report.md,
// comparison.md): the page shows the same text and numbers, with the pictures inline (SVG as
// elements, PNG as data: URIs) and the style in a <style> element, so it opens anywhere without
// fetching anything and without scripts.
//
// The Markdown understood is the subset the writers emit: "#"/"##"/"###" headings, pipe tables
// (header, separator, rows), "- " lists, fenced code blocks, paragraphs, **bold**, `code` and
// lines that are one image, ![alt](file).
#include <functional>
#include <string>

namespace gleanmer::report {

// The HTML that shows the image `src` (e.g. an inline <svg>), or "" when there is none: the page
// then says which picture is missing.
using ImageResolver = std::function<std::string(const std::string& src, const std::string& alt)>;

std::string markdownToHtml(const std::string& markdown, const ImageResolver& images);
// A whole page: doctype, UTF-8, the title, the inline style sheet and `body`.
std::string htmlPage(const std::string& title, const std::string& body);
std::string htmlEscape(const std::string& text);
std::string base64(const std::string& bytes);
// An <img> with the PNG bytes inline as a data: URI.
std::string pngImage(const std::string& png_bytes, const std::string& alt);
// <figure> around the picture's HTML with the caption below it.
std::string figure(const std::string& picture_html, const std::string& caption);

}  // namespace gleanmer::report
