#include "benchmarks/html_report.h"

#include <cmath>
#include <iomanip>
#include <sstream>

#include "apps/report/html.h"
#include "benchmarks/report.h"

namespace gaitlab::bench {

namespace {

std::string cell(const Metric& m, double scale, int precision) {
  if (!m) return "-";
  const double v = *m * scale;
  std::ostringstream s;
  if (v != 0.0 && std::isfinite(v) &&
      (std::abs(v) < std::pow(10.0, -precision) || std::abs(v) >= 1e6)) {
    s << std::scientific << std::setprecision(1) << v;
  } else {
    s << std::fixed << std::setprecision(precision) << v;
  }
  return s.str();
}

}  // namespace

std::string to_html(const std::vector<RunResult>& rows, const std::string& command, int repeats,
                    const std::vector<std::filesystem::path>& svgs) {
  report::Page page("bench-physics results");
  // The Markdown report without its own title (the page has one).
  std::string markdown = to_markdown(rows, command, repeats);
  if (markdown.rfind("# ", 0) == 0) markdown.erase(0, markdown.find('\n') + 1);
  // Its note for benchmarks/RESULTS.md ("do not edit by hand ...") is not about this page.
  if (const std::size_t at = markdown.find("; do not edit by hand"); at != std::string::npos) {
    markdown.erase(at, markdown.find('\n', at) - at);
    markdown.insert(at, 1, '.');
  }
  page.markdown(markdown);

  page.heading(2, "Every run");
  report::Table t;
  t.header = {
      "backend",    "scenario",         "anchoring",      "steps/s",         "foot slip mm",
      "bounce m/s", "contact events/s", "penetration mm", "out of plane mm", "joint separation mm",
      "result"};
  t.numeric = {false, false, false, true, true, true, true, true, true, true, false};
  for (const RunResult& r : rows) {
    if (!r.skipped.empty()) {
      t.rows.push_back({r.backend, r.scenario, r.anchoring ? "on" : "off", "-", "-", "-", "-", "-",
                        "-", "-", "skipped: " + r.skipped});
      continue;
    }
    t.rows.push_back({r.backend, r.scenario, r.anchoring ? "on" : "off",
                      cell(r.steps_per_s, 1.0, 0), cell(r.metric("foot_slip_m"), 1000.0, 2),
                      cell(r.metric("foot_bounce_mps"), 1.0, 3),
                      cell(r.metric("contact_events_per_s"), 1.0, 2),
                      cell(r.metric("max_penetration_m"), 1000.0, 2),
                      cell(r.metric("out_of_plane_m"), 1000.0, 3),
                      cell(r.metric("joint_separation_m"), 1000.0, 3), r.summary});
  }
  page.table(t);

  page.heading(2, "Plots");
  if (svgs.empty()) {
    page.paragraph("No plots: none of the scenarios run here records a trace.");
  }
  for (const std::filesystem::path& svg : svgs) {
    page.svg_figure(report::read_file(svg),
                    svg.filename().string() + " (solid: anchoring off; dashed: anchoring on)");
  }
  return page.str();
}

}  // namespace gaitlab::bench
