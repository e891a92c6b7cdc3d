// What a reader takes in at a glance, checked in headless Chromium at
// 1200 x 800: the report fills the page's width with figures side by side
// and scrolls only down, a method of one configuration is a visible marker,
// figure labels name only the parameters that vary, the distance profile
// has its d_min and collision lines where those distances map; the replay's
// title wraps, its legend is on the screen without scrolling, its ground
// grid has a scale and its top view's goal disc is the scenario's scaled
// goal tolerance. Layout is measured by a script added to a copy of each
// page (getBoundingClientRect, scrollWidth), which writes `key=value` lines
// into the DOM that --dump-dom returns. ctest -L browser.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "support/command.hpp"
#include "support/text.hpp"

namespace bis::host {
namespace {

using bis::testing::count;
using bis::testing::read_file;
using bis::testing::run_bis;
using bis::testing::run_command;
using bis::testing::scratch_dir;

const std::string kSource = BIS_SOURCE_DIR;

// The measuring script: after the page's own scripts have run (and the 3-D
// view has drawn), evaluates `body` (JavaScript filling the object `m`) and
// writes each entry as a line "key=value" into <pre id="measured">.
std::string with_measurement(const std::string& html, const std::string& body) {
  const std::string script =
      "<script>window.addEventListener('load',()=>setTimeout(()=>{"
      "const m={};const se=document.scrollingElement;"
      "m.scrollWidth=se.scrollWidth;m.innerWidth=innerWidth;"
      "m.innerHeight=innerHeight;"
      "const box=(e)=>e?e.getBoundingClientRect():null;" +
      body +
      ";const p=document.createElement('pre');p.id='measured';"
      "p.textContent=Object.keys(m).map((k)=>k+'='+m[k]).join('\\n');"
      "document.body.appendChild(p);},800));</script>";
  const size_t end = html.rfind("</body>");
  EXPECT_NE(end, std::string::npos);
  return html.substr(0, end) + script + html.substr(end);
}

// The key=value lines of <pre id="measured"> in a dump.
std::map<std::string, std::string> measured(const std::string& dom) {
  std::map<std::string, std::string> out;
  const size_t at = dom.find("<pre id=\"measured\">");
  EXPECT_NE(at, std::string::npos) << "the measuring script did not run";
  if (at == std::string::npos) return out;
  const size_t from = dom.find('>', at) + 1;
  std::istringstream lines(dom.substr(from, dom.find("</pre>", from) - from));
  for (std::string line; std::getline(lines, line);) {
    const size_t eq = line.find('=');
    if (eq != std::string::npos) out[line.substr(0, eq)] = line.substr(eq + 1);
  }
  return out;
}

double number(const std::map<std::string, std::string>& m,
              const std::string& key) {
  const auto it = m.find(key);
  EXPECT_NE(it, m.end()) << "not measured: " << key;
  return it == m.end() || it->second.empty() ? std::nan("")
                                             : std::stod(it->second);
}

// The value of attribute `name` in the tag starting at `text[at]`.
std::string attribute(const std::string& text, size_t at,
                      const std::string& name) {
  const std::string tag = text.substr(at, text.find('>', at) - at);
  std::smatch m;
  if (!std::regex_search(tag, m, std::regex(" " + name + "=\"([^\"]*)\"")))
    return "";
  return m[1].str();
}

double number_attribute(const std::string& text, size_t at,
                        const std::string& name) {
  const std::string v = attribute(text, at, name);
  EXPECT_FALSE(v.empty()) << "no attribute " << name;
  return v.empty() ? std::nan("") : std::stod(v);
}

class Glance : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(scratch_dir("glance_" + std::to_string(::getpid())));
    const std::string result = *dir_ + "/smoke.binpb";
    auto r =
        run_bis("sweep --experiment=" + kSource +
                "/scenarios/smoke.experiment --quiet --jobs=2 --out=" + result);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    r = run_bis("report " + result + " --out=" + *dir_ + "/report");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    // A configuration of a grid whose other axes are fixed: ssa with eta 8
    // (d_min 2 and k 2 are the same in all of ssa's configurations).
    r = run_bis(
        "replay " + result +
        " --episode=scenario_000 '--configuration=ball2d/ssa{d_min=2,k=2,"
        "eta=8}' --out=" +
        *dir_ + "/replay_ssa.html");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    // The arms world: lengths scaled by 0.1 (goal tolerance 0.03 m).
    r = run_bis("run --scenario=" + kSource +
                "/scenarios/arms/scenario_000.binpb --robot=arm4dof "
                "--controller=ssa --param d_min=0.2 --trace --out=" +
                *dir_ + "/arms.binpb");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    r = run_bis("replay " + *dir_ + "/arms.binpb --episode=0 --scenarios=" +
                kSource + "/scenarios/arms --out=" + *dir_ + "/arms.html");
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  static void TearDownTestSuite() {
    run_command("rm -rf '" + *dir_ + "'");
    delete dir_;
  }

  // `page` with the measuring script `body`, opened in a 1200 x 800 window
  // (WebGL on SwiftShader, as tests/host/replay_3d_test.cc explains); the
  // DOM after it ran.
  static std::string load(const std::string& page, const std::string& body,
                          const std::string& name,
                          const std::string& fragment = "") {
    if (run_command("command -v chromium").exit_code != 0) {
      ADD_FAILURE() << "chromium is not installed (scripts/install-deps.sh "
                       "installs it); the browser tests need it";
      return "";
    }
    const std::string copy = *dir_ + "/" + name + ".html";
    {
      std::ofstream out(copy);
      out << with_measurement(read_file(page), body);
    }
    const std::string out = *dir_ + "/" + name + ".out";
    const auto r = run_command(
        "timeout 60 chromium --headless=new --disable-gpu "
        "--use-angle=swiftshader --enable-unsafe-swiftshader --no-sandbox "
        "--disable-quic --no-first-run --disable-background-networking "
        "--disable-component-update --disable-sync --hide-scrollbars "
        "--force-device-scale-factor=1 '--host-resolver-rules=MAP * "
        "~NOTFOUND' --window-size=1200,800 --user-data-dir='" +
        *dir_ + "/profile_" + name +
        "' --virtual-time-budget=3000 --dump-dom 'file://" + copy + fragment +
        "' > '" + out + "' 2> '" + out + ".err'");
    EXPECT_EQ(r.exit_code, 0) << read_file(out + ".err");
    return read_file(out);
  }

  static std::string* dir_;
};

std::string* Glance::dir_ = nullptr;

// The report: no sideways scrolling, the trade-off panels of a model in one
// row, the two profiles side by side, three phase graphs a row.
TEST_F(Glance, ReportUsesThePageWidth) {
  const std::string dom =
      load(*dir_ + "/report/report.html",
           "const top=(s)=>[...document.querySelectorAll(s)].map((e)=>"
           "Math.round(box(e).top)+':'+Math.round(box(e).left)+':'+"
           "Math.round(box(e).width)).join(' ');"
           "m.panels=top('#model-ball2d .panels>svg');"
           "m.profiles=top('#profiles>svg');m.phase=top('#phase>figure');"
           "m.right=Math.max(...[...document.querySelectorAll('svg')].map((e)=>"
           "box(e).right))",
           "report_width");
  const auto m = measured(dom);
  EXPECT_LE(number(m, "scrollWidth"), number(m, "innerWidth"));
  EXPECT_EQ(number(m, "innerWidth"), 1200);
  EXPECT_LE(number(m, "right"), 1200);
  // Each "top:left:width" list: how many share the first one's row.
  const auto row = [](const std::string& list) {
    std::istringstream in(list);
    std::vector<std::vector<int>> boxes;
    for (std::string item; in >> item;) {
      std::vector<int> v;
      std::istringstream parts(item);
      for (std::string p; std::getline(parts, p, ':');)
        v.push_back(std::stoi(p));
      boxes.push_back(v);
    }
    int same = 0;
    for (const auto& b : boxes) same += !boxes.empty() && b[0] == boxes[0][0];
    return std::pair{same, boxes};
  };
  const auto [panels, panel_boxes] = row(m.at("panels"));
  EXPECT_EQ(panel_boxes.size(), 3u) << m.at("panels");  // plot, zoom, P(best)
  EXPECT_EQ(panels, 3) << m.at("panels");
  const auto [profiles, profile_boxes] = row(m.at("profiles"));
  ASSERT_EQ(profile_boxes.size(), 2u);
  EXPECT_EQ(profiles, 2) << m.at("profiles");
  // Side by side and together wider than the half page of before.
  EXPECT_GT(profile_boxes[1][1], profile_boxes[0][1] + profile_boxes[0][2]);
  EXPECT_GT(profile_boxes[0][2] + profile_boxes[1][2], 900);
  const auto [phases, phase_boxes] = row(m.at("phase"));
  EXPECT_EQ(phase_boxes.size(), 6u);
  EXPECT_EQ(phases, 3) << m.at("phase");
}

// `none` has one configuration: drawn as an opaque, outlined dot of a
// visible size, and its legend entry is that dot, not a line.
TEST_F(Glance, SingleConfigurationMethodIsAVisibleMarker) {
  const std::string dom =
      load(*dir_ + "/report/report.html",
           "const d=document.querySelector('#tradeoff-ball2d g.series.single "
           "circle');m.width=d?box(d).width:0;m.opacity=d?getComputedStyle(d)."
           "fillOpacity:0;m.stroke=d?d.getAttribute('stroke'):'';"
           "m.singles=document.querySelectorAll('#tradeoff-ball2d g.series."
           "single').length;m.name=d?d.parentNode.dataset.name:''",
           "report_single");
  const auto m = measured(dom);
  EXPECT_EQ(number(m, "singles"), 1);
  EXPECT_EQ(m.at("name"), "none");
  EXPECT_GE(number(m, "width"), 8);
  EXPECT_GE(number(m, "opacity"), 0.9);
  EXPECT_FALSE(m.at("stroke").empty());
  // No frontier for it; its legend swatch is a circle (the others' lines).
  const size_t plot = dom.find("id=\"tradeoff-ball2d\"");
  const std::string svg = dom.substr(plot, dom.find("</svg>", plot) - plot);
  EXPECT_EQ(count(svg, "class=\"series frontier\" data-name=\"none\""), 0);
  const size_t legend = svg.find("<g class=\"legend\"");
  ASSERT_NE(legend, std::string::npos);
  const size_t label = svg.find(">none</text>", legend);
  ASSERT_NE(label, std::string::npos);
  EXPECT_EQ(svg.rfind("<circle", label) > svg.rfind("<line", label), true)
      << "the legend of none is not a dot";
}

// Figure labels: the phase graphs' captions name what varies in the grid
// ("ssa{eta=8}"), the whole id on hover.
TEST_F(Glance, LabelsShowWhatVaries) {
  const std::string dom =
      load(*dir_ + "/report/report.html",
           "m.captions=[...document.querySelectorAll('#phase figcaption')].map("
           "(e)=>e.textContent+'|'+e.title).join(' ')",
           "report_labels");
  const auto m = measured(dom);
  std::istringstream in(m.at("captions"));
  int n = 0;
  for (std::string item; in >> item; ++n) {
    const std::string shown = item.substr(0, item.find('|'));
    const std::string full = item.substr(item.find('|') + 1);
    EXPECT_LE(shown.size(), 24u) << shown;
    EXPECT_LT(shown.size(), full.size()) << shown;
    EXPECT_EQ(full.rfind("ball2d/", 0), 0u) << full;
    // The caption of ssa's configuration names eta only: d_min and k are
    // the same in every ssa configuration of the experiment.
    if (shown.rfind("ssa", 0) == 0) {
      EXPECT_TRUE(std::regex_match(shown, std::regex("ssa\\{eta=[0-9.]+\\}")))
          << shown;
    }
    if (shown.rfind("none", 0) == 0) EXPECT_EQ(shown, "none");
  }
  EXPECT_EQ(n, 6);
}

// The distance profile: a d_min line (sma and sss both at 2 m) and the
// collision line (1 m in the unscaled smoke world) across the whole axis,
// at the heights those distances map to.
TEST_F(Glance, DistanceProfileShowsDminAndCollision) {
  const std::string html = read_file(*dir_ + "/report/report.html");
  const size_t at = html.find("id=\"profile-distance\"");
  ASSERT_NE(at, std::string::npos);
  const std::string plot = html.substr(at, html.find("</svg>", at) - at);
  const size_t frame = plot.rfind("<rect", plot.find("class=\"frame\""));
  const double fy = number_attribute(plot, frame, "y");
  const double fh = number_attribute(plot, frame, "height");
  const double fx = number_attribute(plot, frame, "x");
  const double fw = number_attribute(plot, frame, "width");
  const size_t ay = plot.find("<g class=\"axis y\"");
  const double y0 = number_attribute(plot, ay, "data-min");
  const double y1 = number_attribute(plot, ay, "data-max");
  for (const auto& [role, v] : std::vector<std::pair<std::string, double>>{
           {"dmin", 2}, {"collision", 1}}) {
    SCOPED_TRACE(role);
    const size_t g = plot.find("<g class=\"series " + role + "\"");
    ASSERT_NE(g, std::string::npos);
    EXPECT_EQ(count(plot, "<g class=\"series " + role + "\""), 1);
    const size_t line = plot.find("<polyline", g);
    ASSERT_NE(line, std::string::npos);
    EXPECT_FALSE(attribute(plot, line, "stroke-dasharray").empty());
    std::smatch p;
    const std::string points = attribute(plot, line, "points");
    ASSERT_TRUE(std::regex_match(
        points, p, std::regex("([-0-9.]+),([-0-9.]+) ([-0-9.]+),([-0-9.]+)")))
        << points;
    const double want = fy + (y1 - v) / (y1 - y0) * fh;
    EXPECT_NEAR(std::stod(p[2]), want, 0.01);
    EXPECT_NEAR(std::stod(p[4]), want, 0.01);
    EXPECT_NEAR(std::stod(p[1]), fx, 0.01);
    EXPECT_NEAR(std::stod(p[3]), fx + fw, 0.01);
  }
  EXPECT_NE(plot.find(">d_min 2 m (sma, sss)</text>"), std::string::npos);
  EXPECT_NE(plot.find(">collision 1 m</text>"), std::string::npos);
}

// The replay at 1200 x 800 in the 3-D view: nothing scrolls sideways, the
// legend is on the screen, the grid says its spacing and labels its lines,
// and the title names what tells the configuration apart.
TEST_F(Glance, ReplayFitsTheScreen) {
  const std::string dom = load(
      *dir_ + "/replay_ssa.html",
      "const l=box(document.querySelector('.legend-3d'));"
      "m.legend=[l.left,l.top,l.right,l.bottom].map(Math.round).join(',');"
      "const v=box(document.getElementById('view3d'));m.viewBottom=v.bottom;"
      "const s=document.getElementById('grid-scale');"
      "m.scale=s?s.textContent:'';m.title=document.querySelector('h1')."
      "textContent;m.full=document.querySelector('h1').title",
      "replay_screen");
  EXPECT_NE(dom.find("data-view=\"3d\""), std::string::npos);
  const auto m = measured(dom);
  EXPECT_LE(number(m, "scrollWidth"), number(m, "innerWidth"));
  std::vector<double> l;
  std::istringstream in(m.at("legend"));
  for (std::string v; std::getline(in, v, ',');) l.push_back(std::stod(v));
  ASSERT_EQ(l.size(), 4u);
  EXPECT_GE(l[0], 0);
  EXPECT_GE(l[1], 0);
  EXPECT_LE(l[2], 1200);
  EXPECT_LE(l[3], 800) << "the legend ends below the fold";
  EXPECT_LE(number(m, "viewBottom"), 800);
  EXPECT_EQ(m.at("title"), "ball2d/ssa{eta=8} on scenario_000");
  EXPECT_EQ(m.at("full"), "ball2d/ssa{d_min=2,k=2,eta=8}");
  // The grid: its step in the corner and on the body, lines labelled.
  std::smatch step;
  ASSERT_TRUE(std::regex_search(
      dom, step, std::regex("<body[^>]* data-grid-step=\"([0-9.]+)\"")));
  EXPECT_EQ(m.at("scale"), "grid: " + step[1].str() + " m cells");
  std::smatch labels;
  ASSERT_TRUE(std::regex_search(
      dom, labels, std::regex("<body[^>]* data-grid-labels=\"([0-9]+)\"")));
  EXPECT_GE(std::stoi(labels[1]), 2);
}

// A title with no place to break (an id of 200 characters) wraps rather
// than widening the page.
TEST_F(Glance, ReplayTitleWraps) {
  std::string html = read_file(*dir_ + "/replay_ssa.html");
  const std::string open_tag = ">ball2d/ssa{eta=8} on scenario_000</h1>";
  const size_t at = html.find(open_tag);
  ASSERT_NE(at, std::string::npos);
  html.replace(at, open_tag.size(),
               ">" + std::string(200, 'x') + "{a=1,b=2}</h1>");
  {
    std::ofstream out(*dir_ + "/replay_long.html");
    out << html;
  }
  const auto m =
      measured(load(*dir_ + "/replay_long.html",
                    "const h=box(document.querySelector('h1'));m.right=h.right;"
                    "m.height=h.height",
                    "replay_long_measured"));
  EXPECT_LE(number(m, "scrollWidth"), number(m, "innerWidth"));
  EXPECT_LE(number(m, "right"), 1200);
  EXPECT_GT(number(m, "height"), 40);  // more than one line
}

// The arms world (length_scale 0.1): the top view's goal disc is the scaled
// goal tolerance, 0.03 m, and the d_min circle the controller's d_min.
TEST_F(Glance, TopViewUsesTheScenarioLengths) {
  const std::string dom = load(*dir_ + "/arms.html", "", "arms_top", "#top");
  EXPECT_NE(dom.find("data-view=\"top\""), std::string::npos);
  const size_t goal = dom.find("id=\"goal\"");
  ASSERT_NE(goal, std::string::npos);
  EXPECT_DOUBLE_EQ(number_attribute(dom, dom.rfind('<', goal), "r"), 0.3 * 0.1);
  const size_t dmin = dom.find("id=\"dmin\"");
  ASSERT_NE(dmin, std::string::npos);
  EXPECT_DOUBLE_EQ(number_attribute(dom, dom.rfind('<', dmin), "r"), 0.2);
  // The unscaled smoke world keeps 0.3 m.
  const std::string smoke =
      load(*dir_ + "/replay_ssa.html", "", "smoke_top", "#top");
  const size_t g = smoke.find("id=\"goal\"");
  ASSERT_NE(g, std::string::npos);
  EXPECT_DOUBLE_EQ(number_attribute(smoke, smoke.rfind('<', g), "r"), 0.3);
}

}  // namespace
}  // namespace bis::host
