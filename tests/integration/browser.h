// report.html in a real browser: Debian's chromium, headless, loads the page, runs its
// script and draws it to a screenshot; the page's own check (#check) says how many of its
// pictures were drawn and whether a script failed.
#pragma once
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <regex>
#include <string>

#include "command_run.h"

namespace claydem_test {

struct BrowserView {
  bool ran = false;
  int drawn = -1, pictures = -1, script_errors = -1;
  std::string check;  // the #check element's text
  bool screenshot = false;
};

inline std::string chromium() {
  for (const char* p : {"/usr/bin/chromium", "/usr/bin/chromium-browser"})
    if (std::filesystem::exists(p)) return p;
  return {};
}

// Loads `html` in headless chromium: its DOM after the load event, and a screenshot.
inline BrowserView view_in_browser(const std::filesystem::path& html) {
  namespace fs = std::filesystem;
  BrowserView v;
  const std::string exe = chromium();
  if (exe.empty()) return v;
  const fs::path dom = html.string() + ".dom", shot = html.string() + ".screenshot.png",
                 profile = html.string() + ".profile";
  const std::string common = exe + " --headless --disable-gpu --no-sandbox --no-first-run " +
                             "--user-data-dir=" + profile.string() +
                             " --virtual-time-budget=10000 ";
  const std::string url = "file://" + fs::absolute(html).string();
  v.ran =
      std::system(
          (common + "--dump-dom '" + url + "' > " + dom.string() + " 2> /dev/null").c_str()) == 0;
  const std::string d = slurp(dom);
  std::smatch m;
  if (std::regex_search(d, m, std::regex("<p id=\"check\">([^<]*)</p>"))) v.check = m[1];
  if (std::regex_search(v.check, m, std::regex("pictures drawn: (\\d+) of (\\d+)"))) {
    v.drawn = std::stoi(m[1]);
    v.pictures = std::stoi(m[2]);
  }
  if (std::regex_search(v.check, m, std::regex("script errors: (\\d+)")))
    v.script_errors = std::stoi(m[1]);
  std::system((common + "--hide-scrollbars --window-size=1400,2000 --screenshot=" + shot.string() +
               " '" + url + "' > /dev/null 2>&1")
                  .c_str());
  v.screenshot = fs::exists(shot) && fs::file_size(shot) > 10000;
  fs::remove(dom);
  fs::remove(shot);
  fs::remove_all(profile);
  return v;
}

// Every PNG under `dir` (only its own without `nested`), relative to it.
inline std::vector<std::string> pngs_under(const std::filesystem::path& dir, bool nested) {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir)) {
    const std::string rel = std::filesystem::relative(e.path(), dir).generic_string();
    if (e.is_regular_file() && e.path().extension() == ".png" &&
        (nested || rel.find('/') == std::string::npos))
      out.push_back(rel);
  }
  return out;
}

// report.html of `dir` names every PNG of the folder (its own only, without `nested`: a
// study's or a calibration's, whose runs have reports of their own), and chromium draws every
// one with no script error.
inline void expect_report_renders(const std::filesystem::path& dir, bool nested = true) {
  const std::string html = slurp(dir / "report.html");
  ASSERT_FALSE(html.empty()) << dir / "report.html";
  const std::vector<std::string> pngs = pngs_under(dir, nested);
  for (const auto& p : pngs)
    EXPECT_NE(html.find("src=\"" + p + "\""), std::string::npos) << p << " not in report.html";
  EXPECT_EQ(html.find("http://"), std::string::npos);  // no network
  EXPECT_EQ(html.find("https://"), std::string::npos);
  ASSERT_FALSE(chromium().empty()) << "chromium is not installed (bash scripts/setup.sh)";
  const BrowserView v = view_in_browser(dir / "report.html");
  EXPECT_TRUE(v.ran);
  EXPECT_EQ(v.pictures, static_cast<int>(pngs.size())) << v.check;
  EXPECT_EQ(v.drawn, v.pictures) << v.check;
  EXPECT_EQ(v.script_errors, 0) << v.check;
  EXPECT_TRUE(v.screenshot);
}

}  // namespace claydem_test
