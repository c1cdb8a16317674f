// Reports: the HTML pieces (escaping, base64, plot ticks), report.html of a run of graphs/paper.yaml
// through the binary and of a sweep, and both opened in headless Chromium, which must render them
// without an error (a page with a broken image and a throwing script shows that the check can fail).
#include "reports/html.h"
#include "reports/svg_plot.h"
#include "engine/sweep.h"
#include "tests/node_runner.h"
#include "tests/process.h"

#include <doctest/doctest.h>

#include <cstdlib>
#include <fstream>
#include <map>
#include <regex>

using namespace isoring;
using namespace isoring::engine;
using namespace isoring::reports;
using isoring::testing::read_text;
namespace fs = std::filesystem;

namespace {

int count(const std::string& text, const std::string& what) {
  int n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// The run report of graphs/paper.yaml on the procedural pair, made by the binary once.
// Each test case gets its own folders (`user` names it): ctest runs test cases as concurrent processes,
// which must not clear each other's run.
fs::path paper_run(const std::string& user) {
  static std::map<std::string, fs::path> done;
  if (auto it = done.find(user); it != done.end()) return it->second;
  const fs::path dir = [&] {
    const fs::path d = testing::fresh_dir("report-run-" + user) / "run";
    const fs::path graph = testing::source_dir() / "graphs" / "paper.yaml";
    const int code = testing::wait_exit(testing::spawn(
        {ISORING_BINARY, "run", graph.string(), "--out", d.string(), "-q"}, d.parent_path() / "output.txt"));
    REQUIRE_MESSAGE(code == 0, read_text(d.parent_path() / "output.txt"));
    return d;
  }();
  return done[user] = dir;
}

const std::string kSweep = testing::kSmallPairGraph + R"(
sweep:
  affinity.sd1: [0.1, 0.3, 0.5]
  match.method: [greedy, hungarian]
)";

fs::path sweep_run(const std::string& user) {
  static std::map<std::string, fs::path> done;
  if (auto it = done.find(user); it != done.end()) return it->second;
  const fs::path dir = [&] {
    const fs::path d = testing::fresh_dir("report-sweep-" + user) / "sweep";
    SweepOptions options;
    options.out_dir = d;
    const SweepSummary s = run_sweep(plan_sweep_text(kSweep, "sweep.yaml", {}), options);
    REQUIRE(s.ok == 6);
    return d;
  }();
  return done[user] = dir;
}

// <body data-status=...> after Chromium has loaded the page and run its scripts.
struct Rendered {
  std::string status, body_tag, dom;
};

}  // namespace

TEST_CASE("html: escaping and base64 (RFC 4648 test vectors)") {
  CHECK(html_escape("a<b & \"c\" 'd'>") == "a&lt;b &amp; &quot;c&quot; &#39;d&#39;&gt;");
  CHECK(base64("") == "");
  CHECK(base64("f") == "Zg==");
  CHECK(base64("fo") == "Zm8=");
  CHECK(base64("foo") == "Zm9v");
  CHECK(base64("foob") == "Zm9vYg==");
  CHECK(base64("foobar") == "Zm9vYmFy");
  CHECK(base64(std::string("\xff\x00\x80", 3)) == "/wCA");
}

TEST_CASE("svg plot: round ticks, escaped labels, non-finite points left out") {
  auto same = [](const std::vector<double>& a, const std::vector<double>& b) {
    if (a.size() != b.size()) return false;
    for (size_t i = 0; i < a.size(); ++i)
      if (std::abs(a[i] - b[i]) > 1e-12) return false;
    return true;
  };
  CHECK(same(svg::nice_ticks(0, 1, 6), {0, 0.2, 0.4, 0.6, 0.8, 1.0}));
  CHECK(same(svg::nice_ticks(0.065, 0.105, 5), {0.07, 0.08, 0.09, 0.1}));
  CHECK(same(svg::nice_ticks(-3, 12, 4), {0, 5, 10}));
  svg::Plot plot;
  plot.title = "a < b";
  plot.series.push_back({"s", {{0, 1}, {1, NAN}, {2, 3}}, true, true, ""});
  const std::string s = svg::render_svg(plot);
  CHECK(s.find("a &lt; b") != std::string::npos);
  CHECK(count(s, "<circle") == 2);
  CHECK(s.find("nan") == std::string::npos);
}

TEST_CASE("isoring run graphs/paper.yaml leaves matches.png and a self-contained report.html") {
  const fs::path dir = paper_run("files");
  for (std::string f :
       {"matches.png", "descriptor.png", "matches.view.json", "report.html", "metrics.json", "correspondences.csv"})
    CHECK_MESSAGE(fs::exists(dir / f), f);
  const std::string html = read_text(dir / "report.html");
  CHECK(count(html, "src=\"data:image/png;base64,") == 2);
  CHECK(html.find("Cumulative error") != std::string::npos);
  CHECK(html.find("<canvas class=\"view\"") != std::string::npos);
  CHECK(html.find("best_error") != std::string::npos);
  // Offline: nothing is fetched from anywhere.
  CHECK(html.find("http://") == html.find("http://www.w3.org/2000/svg"));
  CHECK(html.find("https://") == std::string::npos);
  CHECK(html.find("src=\"http") == std::string::npos);
}

TEST_CASE("a sweep's report.html plots the error against each swept parameter") {
  const std::string html = read_text(sweep_run("plots") / "report.html");
  CHECK(count(html, "<svg ") == 2);
  CHECK(html.find("best_error against affinity.sd1") != std::string::npos);
  CHECK(html.find("best_error against match.method") != std::string::npos);
  CHECK(html.find("Best points by best_error") != std::string::npos);
  CHECK(count(html, "<tr><td>") >= 6 + 2);  // six best points, two axes
}

TEST_CASE("headless Chromium renders the run and sweep reports without errors") {
  const fs::path chromium = testing::find_program("chromium");
  if (chromium.empty()) {
    // CI installs Chromium (.ci/run), so there a missing one is a failure, not a skip.
    REQUIRE_MESSAGE(std::getenv("CI") == nullptr, "chromium is not installed, and CI must run this test");
    MESSAGE("skipped: chromium is not installed (Debian package chromium)");
    return;
  }
  const fs::path dir = testing::fresh_dir("report-chromium");
  // A page whose image cannot decode and whose script throws: the check must report both.
  std::ofstream(dir / "broken.html") << html_page("broken", "<img alt=\"bad\" src=\"data:image/png;base64,AAAA\">",
                                                  "undefined_function();");
  const std::vector<std::pair<std::string, fs::path>> pages = {{"run", paper_run("chromium") / "report.html"},
                                                               {"sweep", sweep_run("chromium") / "report.html"},
                                                               {"broken", dir / "broken.html"}};
  std::vector<pid_t> children;
  for (const auto& [name, page] : pages)
    children.push_back(
        testing::spawn({"/usr/bin/timeout", "120", chromium.string(), "--headless=new", "--no-sandbox", "--disable-gpu",
                        "--user-data-dir=" + (dir / ("profile-" + name)).string(), "--virtual-time-budget=5000",
                        "--dump-dom", "file://" + fs::absolute(page).string()},
                       dir / (name + ".dom")));
  for (pid_t c : children) CHECK(testing::wait_exit(c) == 0);
  auto body = [&](const std::string& name) {
    std::smatch m;
    const std::string dom = read_text(dir / (name + ".dom"));
    return std::regex_search(dom, m, std::regex("<body[^>]*>")) ? m.str() : "no <body> in: " + dom.substr(0, 2000);
  };
  const std::string run = body("run"), sweep = body("sweep"), broken = body("broken");
  CHECK_MESSAGE(run.find("data-status=\"ok\"") != std::string::npos, run);
  CHECK_MESSAGE(run.find("data-images=\"2\"") != std::string::npos, run);
  CHECK_MESSAGE(run.find("data-plots=\"1\"") != std::string::npos, run);
  CHECK(read_text(dir / "run.dom").find("data-drawn=\"") != std::string::npos);  // the interactive view drew
  CHECK_MESSAGE(sweep.find("data-status=\"ok\"") != std::string::npos, sweep);
  CHECK_MESSAGE(sweep.find("data-plots=\"2\"") != std::string::npos, sweep);
  CHECK_MESSAGE(broken.find("data-status=\"errors: ") != std::string::npos, broken);
  CHECK_MESSAGE(broken.find("undefined_function") != std::string::npos, broken);
  CHECK_MESSAGE(broken.find("image not decoded: bad") != std::string::npos, broken);
}
