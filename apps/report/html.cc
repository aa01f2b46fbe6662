#include "apps/report/html.h"

#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "util/atomic_file.h"
#include "util/error.h"
#include "util/read_file.h"

namespace gaitlab::report {

std::string escape(std::string_view text) {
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
        out += c;
    }
  }
  return out;
}

std::string base64(std::string_view bytes) {
  static constexpr char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 3 <= bytes.size(); i += 3) {
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16 |
                       static_cast<unsigned char>(bytes[i + 1]) << 8 |
                       static_cast<unsigned char>(bytes[i + 2]);
    out += kAlphabet[v >> 18 & 63];
    out += kAlphabet[v >> 12 & 63];
    out += kAlphabet[v >> 6 & 63];
    out += kAlphabet[v & 63];
  }
  const std::size_t rest = bytes.size() - i;
  if (rest > 0) {
    unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    if (rest == 2) v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    out += kAlphabet[v >> 18 & 63];
    out += kAlphabet[v >> 12 & 63];
    out += rest == 2 ? kAlphabet[v >> 6 & 63] : '=';
    out += '=';
  }
  return out;
}

std::string data_uri(std::string_view mime, std::string_view bytes) {
  return "data:" + std::string(mime) + ";base64," + base64(bytes);
}

namespace {

// Removes every attribute `name="..."` / `name='...'` (with the white space before it) from
// the text of a start tag.
std::string drop_attribute(std::string tag, const std::string& name) {
  for (std::size_t pos = 0; (pos = tag.find(name + "=", pos)) != std::string::npos;) {
    const bool at_start = pos > 0 && (tag[pos - 1] == ' ' || tag[pos - 1] == '\n' ||
                                      tag[pos - 1] == '\t' || tag[pos - 1] == '\r');
    const std::size_t q = pos + name.size() + 1;
    if (!at_start || q >= tag.size() || (tag[q] != '"' && tag[q] != '\'')) {
      pos = q;
      continue;
    }
    const std::size_t end = tag.find(tag[q], q + 1);
    if (end == std::string::npos) break;
    std::size_t from = pos;
    while (from > 0 && (tag[from - 1] == ' ' || tag[from - 1] == '\n' || tag[from - 1] == '\t' ||
                        tag[from - 1] == '\r')) {
      --from;
    }
    tag.erase(from, end + 1 - from);
    tag.insert(from, 1, ' ');
    pos = from + 1;
  }
  return tag;
}

void replace_all(std::string& s, const std::string& from, const std::string& to) {
  for (std::size_t pos = 0; (pos = s.find(from, pos)) != std::string::npos; pos += to.size()) {
    s.replace(pos, from.size(), to);
  }
}

}  // namespace

std::string inline_svg(std::string_view svg_text, std::string_view id_prefix) {
  const std::size_t start = svg_text.find("<svg");
  if (start == std::string_view::npos) throw std::invalid_argument("not an SVG: no <svg element");
  std::string svg(svg_text.substr(start));
  const std::size_t tag_end = svg.find('>');
  if (tag_end == std::string::npos) throw std::invalid_argument("not an SVG: <svg is not closed");
  std::string tag = svg.substr(0, tag_end);
  tag = drop_attribute(tag, "xmlns");
  tag = drop_attribute(tag, "xmlns:xlink");
  svg = tag + svg.substr(tag_end);

  // Every id defined in the document, then each definition and reference renamed.
  std::vector<std::string> ids;
  for (const char quote : {'"', '\''}) {
    const std::string key = std::string(" id=") + quote;
    for (std::size_t pos = 0; (pos = svg.find(key, pos)) != std::string::npos;) {
      const std::size_t from = pos + key.size();
      const std::size_t end = svg.find(quote, from);
      if (end == std::string::npos) break;
      ids.push_back(svg.substr(from, end - from));
      pos = end;
    }
  }
  const std::string prefix(id_prefix);
  for (const std::string& id : ids) {
    for (const char quote : {'"', '\''}) {
      const std::string q(1, quote);
      replace_all(svg, " id=" + q + id + q, " id=" + q + prefix + id + q);
      replace_all(svg, "href=" + q + "#" + id + q, "href=" + q + "#" + prefix + id + q);
    }
    replace_all(svg, "url(#" + id + ")", "url(#" + prefix + id + ")");
  }
  // Trailing white space after </svg>.
  const std::size_t close = svg.rfind("</svg>");
  if (close != std::string::npos) svg.erase(close + 6);
  return svg;
}

namespace {

// `code` and **bold** inside a line of text; the rest escaped.
std::string inline_markdown(std::string_view text) {
  std::string out;
  bool bold = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '`') {
      const std::size_t end = text.find('`', i + 1);
      if (end != std::string_view::npos) {
        out += "<code>" + escape(text.substr(i + 1, end - i - 1)) + "</code>";
        i = end;
        continue;
      }
    }
    if (text.substr(i, 2) == "**") {
      if (bold || text.find("**", i + 2) != std::string_view::npos) {
        out += bold ? "</strong>" : "<strong>";
        bold = !bold;
        ++i;
        continue;
      }
    }
    out += escape(text.substr(i, 1));
  }
  if (bold) out += "</strong>";
  return out;
}

std::string trim(std::string_view s) {
  const std::size_t a = s.find_first_not_of(" \t\r");
  if (a == std::string_view::npos) return "";
  const std::size_t b = s.find_last_not_of(" \t\r");
  return std::string(s.substr(a, b - a + 1));
}

std::vector<std::string> table_cells(std::string_view line) {
  std::string s = trim(line);
  if (!s.empty() && s.front() == '|') s.erase(0, 1);
  if (!s.empty() && s.back() == '|') s.pop_back();
  std::vector<std::string> cells;
  std::size_t from = 0;
  while (true) {
    const std::size_t bar = s.find('|', from);
    cells.push_back(
        trim(s.substr(from, bar == std::string::npos ? std::string::npos : bar - from)));
    if (bar == std::string::npos) break;
    from = bar + 1;
  }
  return cells;
}

bool is_separator_row(std::string_view line) {
  const std::string s = trim(line);
  if (s.empty() || s.front() != '|') return false;
  for (char c : s) {
    if (c != '|' && c != '-' && c != ':' && c != ' ') return false;
  }
  return true;
}

bool looks_numeric(const std::string& cell) {
  if (cell.empty() || cell == "-") return true;
  std::size_t digits = 0;
  for (char c : cell) {
    if (c >= '0' && c <= '9') {
      ++digits;
    } else if (c != '.' && c != '-' && c != '+' && c != 'e' && c != ',' && c != ' ') {
      return false;
    }
  }
  return digits > 0;
}

}  // namespace

std::string markdown_to_html(std::string_view markdown) {
  std::vector<std::string> lines;
  {
    std::string text(markdown);
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) lines.push_back(line);
  }
  std::string out;
  std::string paragraph;
  const auto flush_paragraph = [&] {
    if (!paragraph.empty()) out += "<p>" + inline_markdown(paragraph) + "</p>\n";
    paragraph.clear();
  };
  for (std::size_t i = 0; i < lines.size();) {
    const std::string line = trim(lines[i]);
    if (line.empty()) {
      flush_paragraph();
      ++i;
      continue;
    }
    if (line[0] == '#') {
      flush_paragraph();
      std::size_t level = line.find_first_not_of('#');
      const std::string text = trim(line.substr(level == std::string::npos ? line.size() : level));
      level = std::min<std::size_t>(level == std::string::npos ? 1 : level, 4);
      out += "<h" + std::to_string(level) + ">" + inline_markdown(text) + "</h" +
             std::to_string(level) + ">\n";
      ++i;
      continue;
    }
    if (line.rfind("- ", 0) == 0) {
      flush_paragraph();
      out += "<ul>\n";
      while (i < lines.size() && trim(lines[i]).rfind("- ", 0) == 0) {
        std::string item = trim(lines[i]).substr(2);
        ++i;
        // Continuation lines (indented, not a new item or block).
        while (i < lines.size() && !trim(lines[i]).empty() && lines[i][0] == ' ' &&
               trim(lines[i]).rfind("- ", 0) != 0) {
          item += ' ';
          item += trim(lines[i]);
          ++i;
        }
        out += "<li>" + inline_markdown(item) + "</li>\n";
      }
      out += "</ul>\n";
      continue;
    }
    if (line[0] == '|' && i + 1 < lines.size() && is_separator_row(lines[i + 1])) {
      flush_paragraph();
      Table t;
      t.header = table_cells(line);
      i += 2;
      while (i < lines.size() && trim(lines[i]).rfind('|', 0) == 0) {
        t.rows.push_back(table_cells(lines[i]));
        ++i;
      }
      // Cells may hold `code`/**bold**: convert them here, so table_html must not escape again.
      std::string html = "<div class=\"table\"><table>\n<thead><tr>";
      for (const std::string& h : t.header) html += "<th>" + inline_markdown(h) + "</th>";
      html += "</tr></thead>\n<tbody>\n";
      for (const auto& row : t.rows) {
        html += "<tr>";
        for (const std::string& c : row) {
          html += std::string(looks_numeric(c) ? "<td class=\"num\">" : "<td>") +
                  inline_markdown(c) + "</td>";
        }
        html += "</tr>\n";
      }
      html += "</tbody></table></div>\n";
      out += html;
      continue;
    }
    paragraph += (paragraph.empty() ? "" : " ") + line;
    ++i;
  }
  flush_paragraph();
  return out;
}

std::string table_html(const Table& table) {
  const auto numeric = [&](std::size_t c) { return c < table.numeric.size() && table.numeric[c]; };
  std::string html = "<div class=\"table\"><table>\n<thead><tr>";
  for (std::size_t c = 0; c < table.header.size(); ++c) {
    html +=
        std::string(numeric(c) ? "<th class=\"num\">" : "<th>") + escape(table.header[c]) + "</th>";
  }
  html += "</tr></thead>\n<tbody>\n";
  for (const auto& row : table.rows) {
    html += "<tr>";
    for (std::size_t c = 0; c < row.size(); ++c) {
      html += std::string(numeric(c) ? "<td class=\"num\">" : "<td>") + escape(row[c]) + "</td>";
    }
    html += "</tr>\n";
  }
  return html + "</tbody></table></div>\n";
}

namespace {

constexpr const char* kStyle = R"(
:root { color-scheme: light; }
body { font-family: "DejaVu Sans", "Helvetica Neue", Arial, sans-serif; font-size: 15px;
       line-height: 1.45; color: #1d2330; background: #f6f7f9; margin: 0; }
main { max-width: 1100px; margin: 0 auto; padding: 18px 28px 40px; background: #ffffff;
       min-height: 100vh; box-shadow: 0 0 12px rgba(0, 0, 0, 0.06); }
h1 { font-size: 26px; margin: 6px 0 14px; color: #14305a; }
h2 { font-size: 20px; margin: 28px 0 10px; padding-bottom: 4px; border-bottom: 2px solid #dfe5ee;
     color: #14305a; }
h3 { font-size: 17px; margin: 20px 0 8px; }
h4 { font-size: 15px; margin: 16px 0 6px; }
p, li { max-width: 78em; }
code, pre { font-family: "DejaVu Sans Mono", Menlo, Consolas, monospace; font-size: 13px; }
code { background: #eef1f5; padding: 1px 4px; border-radius: 3px; }
pre { background: #f3f5f8; border: 1px solid #dde2e9; padding: 10px 12px; overflow-x: auto;
      max-height: 420px; }
div.table { overflow-x: auto; margin: 10px 0 16px; }
table { border-collapse: collapse; font-size: 13.5px; }
th, td { border: 1px solid #d5dbe3; padding: 4px 9px; text-align: left; vertical-align: top; }
th { background: #e9eef5; }
tbody tr:nth-child(even) { background: #f7f9fb; }
td.num, th.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
figure { margin: 14px 0 22px; }
figure svg { width: 100%; height: auto; max-width: 900px; display: block;
             border: 1px solid #e3e7ee; }
figure img { max-width: 100%; height: auto; display: block; border: 1px solid #e3e7ee; }
figcaption { font-size: 13.5px; color: #4a5466; margin-top: 6px; max-width: 78em; }
.note { color: #4a5466; font-size: 13.5px; }
.warn { background: #fff4e0; border-left: 4px solid #e8a33d; padding: 6px 10px; }
dl.facts { display: grid; grid-template-columns: max-content minmax(0, 1fr) max-content minmax(0, 1fr);
           gap: 3px 16px; margin: 8px 0; }
dl.facts dt { font-weight: bold; color: #33415a; }
dl.facts dd { margin: 0; overflow-wrap: anywhere; }
)";

// The self-check (see html.h): errors of scripts and pictures, seen in the capture phase.
constexpr const char* kCheckScript = R"(
(function () {
  var problems = [];
  window.addEventListener('error', function (e) {
    var t = e.target;
    if (t && t !== window && t.tagName) {
      problems.push('could not load a ' + t.tagName.toLowerCase());
    } else {
      problems.push('script error: ' + (e.message || 'unknown'));
    }
  }, true);
  window.addEventListener('load', function () {
    var images = document.images;
    for (var i = 0; i < images.length; i++) {
      if (!images[i].complete || images[i].naturalWidth === 0) {
        problems.push('picture ' + (i + 1) + ' did not decode');
      }
    }
    document.documentElement.setAttribute('data-report-status',
        problems.length === 0 ? 'ok' : 'errors: ' + problems.join('; '));
  });
})();
)";

}  // namespace

Page::Page(std::string title) : title_(std::move(title)) {}

void Page::heading(int level, std::string_view text) {
  level = std::clamp(level, 1, 4);
  body_ +=
      "<h" + std::to_string(level) + ">" + escape(text) + "</h" + std::to_string(level) + ">\n";
}

void Page::paragraph(std::string_view text) {
  body_ += "<p>" + escape(text) + "</p>\n";
}

void Page::html(std::string_view fragment) {
  body_ += fragment;
  if (!fragment.empty() && fragment.back() != '\n') body_ += '\n';
}

void Page::preformatted(std::string_view text) {
  body_ += "<pre>" + escape(text) + "</pre>\n";
}

void Page::svg_figure(std::string_view svg, std::string_view caption) {
  ++figures_;
  std::string prefix = "f";
  prefix += std::to_string(figures_);
  prefix += '-';
  body_ += "<figure>\n" + inline_svg(svg, prefix) + "\n<figcaption>" + escape(caption) +
           "</figcaption>\n</figure>\n";
}

void Page::image_figure(std::string_view mime, std::string_view bytes, std::string_view alt,
                        std::string_view caption, int max_width_px) {
  ++figures_;
  body_ +=
      "<figure>\n<img src=\"" + data_uri(mime, bytes) + "\" alt=\"" + escape(alt) + "\"" +
      (max_width_px > 0 ? " style=\"max-width: min(100%, " + std::to_string(max_width_px) + "px)\""
                        : std::string()) +
      ">\n<figcaption>" + escape(caption) + "</figcaption>\n</figure>\n";
}

std::string Page::str() const {
  return "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
         "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
         "<title>" +
         escape(title_) + "</title>\n<style>" + kStyle + "</style>\n<script>" + kCheckScript +
         "</script>\n</head>\n<body>\n<main>\n<h1>" + escape(title_) + "</h1>\n" + body_ +
         "</main>\n</body>\n</html>\n";
}

void Page::write(const std::filesystem::path& path) const {
  write_file_atomically(path, str());
}

std::string read_file(const std::filesystem::path& path) {
  return read_file_bounded(path, kDataFileLimit);
}

}  // namespace gaitlab::report
