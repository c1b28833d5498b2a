// report.html: a self-contained page in the output folder (it references only files beside
// it) that a researcher can send to a colleague: the rock and the test, the measures beside
// the laboratory targets with their errors, the stress–strain plot, the packing at the start,
// the peak and the end, the parameters in the paper's units, and the provenance.
#pragma once

#include "workbench/run/run_summary.h"
#include "workbench/preset/scenario.h"

#include <string>
#include <vector>

namespace rockdem::workbench {

// `summary`: what the run measured; `images` the pictures in the folder to show, by name.
std::string report_html(const Scenario& scenario, const RunSummary& summary, const std::vector<std::string>& images);

// How a measure is shown in the report: "3.499 MPa", "4.82 GPa", "0.726 ‰", "23.6 %".
std::string format_measure(const std::string& key, double value);

std::string html_escape(const std::string& text);  // <, >, & and " as entities
// The start of every rockdem HTML page, up to its <h1> (title and heading escaped), and its end.
std::string html_page_start(const std::string& title, const std::string& heading);
inline const std::string html_page_end = "</body></html>\n";

}  // namespace rockdem::workbench
