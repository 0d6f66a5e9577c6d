#include "claydem/report/run_report_part.h"

#include "claydem/io/output_dir.h"
#include "claydem/io/render_png.h"
#include "claydem/report/figures.h"
#include "claydem/report/report_html.h"

namespace claydem::report {

void RunReportPart::finish(const step::Simulation& sim, run::RunEnd& end) {
  nlohmann::json& summary = end.summary;
  io::render_png(sim, dir_.path("final.png"),
                 final_picture_title(sc_.title.empty() ? sc_.file : sc_.title, sim, summary));
  io::write_file_atomic(dir_.path("scenario.toml"),
                        scenario_as_run(sc_.file, sc_.source_text, sc_.overrides));
  // report.txt: what the parts before this one said of the run (the cover's figures, the
  // quasi-static check), the text the command prints at the end
  if (!end.report_text.empty()) {
    io::write_file_atomic(dir_.path("report.txt"), end.report_text);
    summary["files"].push_back("report.txt");
  }
  summary["files"].push_back("final.png");
  summary["files"].push_back("scenario.toml");
  summary["files"].push_back("report.html");
  write_report_html(dir_.path(""), summary);
}

}  // namespace claydem::report
