// The report of a small real run in a real browser: headless Chromium with
// the network disabled loads OUT/report.html, its DOM holds the matrix with
// one row per run and the plots, the screenshot is not blank, no console
// message is printed; `faultbench report --pdf` renders and pdftotext finds
// the verdict table. Needs the test-only packages chromium and poppler-utils
// (ci/install-deps --tests); registered only when chromium is found.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "cli_process.h"

namespace fs = std::filesystem;
using faultbench::testing::RunFaultbench;

namespace {

std::string ReadAll(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

int Shell(const std::string& command) {
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string Chromium(const fs::path& profile, const std::string& args, const fs::path& page) {
  return std::string(FAULTBENCH_CHROMIUM) +
         " --headless --no-sandbox --disable-gpu --disable-background-networking "
         "--disable-component-update --disable-sync --no-first-run --enable-logging=stderr "
         "--user-data-dir=" + profile.string() + " " + args + " file://" + page.string();
}

class ReportBrowser : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = fs::temp_directory_path() / ("fb_report_browser_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_ / "profile");
    out_ = root_ / "out";
    run_ = RunFaultbench("run --case human_push --controller energy_aware_impedance --case nominal "
                         "--controller cartesian_impedance --jobs 2 --out " + out_.string(),
                         root_ / "run.log");
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }
  static fs::path root_, out_;
  static faultbench::testing::CliResult run_;
};
fs::path ReportBrowser::root_, ReportBrowser::out_;
faultbench::testing::CliResult ReportBrowser::run_;

TEST_F(ReportBrowser, DomHoldsTheMatrixOneRowPerRunAndThePlotsWithoutConsoleMessages) {
  ASSERT_EQ(run_.exit_code, 0) << run_.output;
  ASSERT_TRUE(fs::exists(out_ / "report.html")) << run_.output;
  const fs::path dom = root_ / "dom.html", log = root_ / "dom.log";
  ASSERT_EQ(Shell(Chromium(root_ / "profile", "--dump-dom", out_ / "report.html") + " >" +
                  dom.string() + " 2>" + log.string()), 0) << ReadAll(log);
  const std::string html = ReadAll(dom);
  ASSERT_NE(html.find("id=\"matrix\""), std::string::npos);
  const std::regex row("<tr class=\"run\" data-run=\"([a-z_]+/[a-z_]+)\">");
  std::vector<std::string> runs;
  for (auto it = std::sregex_iterator(html.begin(), html.end(), row); it != std::sregex_iterator(); ++it) {
    runs.push_back((*it)[1]);
  }
  // 2 cases x 2 controllers.
  EXPECT_EQ(runs.size(), 4u);
  EXPECT_NE(std::find(runs.begin(), runs.end(), "human_push/energy_aware_impedance"), runs.end());
  size_t svgs = 0;
  for (size_t p = html.find("<svg"); p != std::string::npos; p = html.find("<svg", p + 1)) ++svgs;
  EXPECT_GE(svgs, 4u * 5u);  // forces, golden band, energy, power, TCP, screw per run
  EXPECT_NE(html.find("class=\"plot-decider\""), std::string::npos);
  EXPECT_EQ(ReadAll(log).find("CONSOLE"), std::string::npos) << ReadAll(log);
}

TEST_F(ReportBrowser, TheScreenshotIsNotBlank) {
  ASSERT_EQ(run_.exit_code, 0) << run_.output;
  // Oracle: a blank page's screenshot of the same size.
  const fs::path blank = root_ / "blank.html";
  std::ofstream(blank) << "<!DOCTYPE html><html><body></body></html>";
  const std::string size = "--window-size=1200,1600 --hide-scrollbars";
  ASSERT_EQ(Shell(Chromium(root_ / "profile", size + " --screenshot=" + (root_ / "blank.png").string(), blank) +
                  " >/dev/null 2>&1"), 0);
  ASSERT_EQ(Shell(Chromium(root_ / "profile", size + " --screenshot=" + (root_ / "report.png").string(),
                           out_ / "report.html") + " >/dev/null 2>&1"), 0);
  const auto blank_bytes = fs::file_size(root_ / "blank.png");
  const auto report_bytes = fs::file_size(root_ / "report.png");
  EXPECT_GT(report_bytes, 10 * blank_bytes) << "report " << report_bytes << " bytes, blank " << blank_bytes;
}

TEST_F(ReportBrowser, PdfRendersAndHoldsTheVerdictTable) {
  ASSERT_EQ(run_.exit_code, 0) << run_.output;
  const auto r = RunFaultbench("report " + out_.string() + " --pdf", root_ / "pdf.log");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_TRUE(fs::exists(out_ / "report.pdf"));
  const fs::path text = root_ / "report.txt";
  ASSERT_EQ(Shell("pdftotext -layout " + (out_ / "report.pdf").string() + " " + text.string()), 0);
  const std::string t = ReadAll(text);
  EXPECT_NE(t.find("Case × controller"), std::string::npos);
  EXPECT_TRUE(std::regex_search(t, std::regex("human_push +energy_aware_impedance +pass"))) << t.substr(0, 4000);
  EXPECT_TRUE(std::regex_search(t, std::regex("nominal +cartesian_impedance +pass")));
}

TEST_F(ReportBrowser, VerifyPassesOnTheFreshFolder) {
  ASSERT_EQ(run_.exit_code, 0) << run_.output;
  const auto r = RunFaultbench("verify " + out_.string(), root_ / "verify.log");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("0 problem(s)"), std::string::npos) << r.output;
}

}  // namespace
