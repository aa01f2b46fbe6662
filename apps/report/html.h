// Self-contained HTML reports: one file that opens from disk and fetches nothing (no server, no
// network, no external fonts, scripts or style sheets). Plots are inline SVG, pictures are
// base64 data: URIs, tables are HTML tables. Used by `evolve` (report.html in its run folder)
// and `bench-physics --report FILE`.
//
// Every page carries a tiny inline script that checks the page itself: it records script
// errors and pictures that failed to decode, and when the page has loaded sets the attribute
// data-report-status on <html> to "ok" or to "errors: ..." (a test reads it with a headless
// browser's --dump-dom).
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace gaitlab::report {

// Text for HTML content and attribute values: & < > " ' escaped.
std::string escape(std::string_view text);

// Standard base64 (RFC 4648, with padding).
std::string base64(std::string_view bytes);

// "data:MIME;base64,..." for these bytes.
std::string data_uri(std::string_view mime, std::string_view bytes);

// An SVG document (as gnuplot writes it) made fit to sit inside an HTML page: the XML
// declaration, DOCTYPE and comments before <svg> are dropped, the xmlns declarations too
// (HTML's parser puts <svg> in the SVG namespace itself), and every id, with the references
// to it (#id, url(#id)), gets `id_prefix` in front, so that several plots in one page do not
// share ids. Throws std::invalid_argument if there is no <svg element.
std::string inline_svg(std::string_view svg, std::string_view id_prefix);

// The Markdown that gaitlab's own reports are written in, to HTML: # headings, paragraphs,
// "- " bullet lists, pipe tables (a header row, a |---| row, body rows), `code` and **bold**.
// Everything else is text (escaped).
std::string markdown_to_html(std::string_view markdown);

struct Table {
  std::vector<std::string> header;             // text
  std::vector<std::vector<std::string>> rows;  // text
  std::vector<bool> numeric;                   // per column: right-aligned (optional)
};
std::string table_html(const Table& table);

// A page, built in order.
class Page {
 public:
  explicit Page(std::string title);

  void heading(int level, std::string_view text);  // level 1-4
  void paragraph(std::string_view text);
  void html(std::string_view fragment);  // already HTML
  void markdown(std::string_view text) { html(markdown_to_html(text)); }
  void table(const Table& table) { html(table_html(table)); }
  void preformatted(std::string_view text);
  // A figure with an inline SVG plot (inline_svg) and a caption.
  void svg_figure(std::string_view svg, std::string_view caption);
  // A figure with a picture embedded as a data: URI (e.g. "image/gif"), at most max_width_px
  // wide on the page (0: its own width).
  void image_figure(std::string_view mime, std::string_view bytes, std::string_view alt,
                    std::string_view caption, int max_width_px = 0);

  std::string str() const;
  // Writes str() atomically (util/atomic_file.h).
  void write(const std::filesystem::path& path) const;

 private:
  std::string title_;
  std::string body_;
  int figures_ = 0;
};

// The bytes of a file the program wrote (util/read_file.h, kDataFileLimit); throws Error naming
// it if it cannot be read.
std::string read_file(const std::filesystem::path& path);

}  // namespace gaitlab::report
