// Snapshot tests: pictures and curves against golden files in tests/golden/.
//
// Images: decoded and compared pixel by pixel; a pixel differs when any channel differs by
// more than 16 (of 255), and at most 0.5 % of the pixels may differ. llvmpipe renders the
// same bits run after run, but another Mesa build may move anti-aliased edges by a level or
// two. Curves: column by column, within the relative tolerance and the per-column absolute
// floors each golden states in its first line (check_csv). Refresh the goldens after an
// intended change with
//     scripts/refresh-golden.sh
// (it runs these tests with ROCKDEM_UPDATE_GOLDEN=1, which writes instead of comparing).
#include "paper_sets.h"
#include "render/png.h"
#include "workbench/run/assembly_run.h"
#include "workbench/output/figures.h"
#include "workbench/run/micro_run.h"
#include "workbench/live/session.h"
#include "workbench/output/assembly_outputs.h"
#include "workbench/output/micro_outputs.h"

#include <doctest/doctest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <vector>
#include <stdexcept>
#include <map>
#include <unistd.h>

using namespace rockdem;

namespace {

const std::string golden_dir = std::string(ROCKDEM_SOURCE_DIR) + "/tests/golden/";

bool updating() { return std::getenv("ROCKDEM_UPDATE_GOLDEN") != nullptr; }

std::string read(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

void check_image(const std::string& name, const std::string& png) {
    const std::string path = golden_dir + name;
    if (updating()) {
        std::ofstream(path, std::ios::binary) << png;
        MESSAGE("wrote " << path);
        return;
    }
    const std::string golden = read(path);
    REQUIRE_MESSAGE(!golden.empty(), "no golden " << path << ": run scripts/refresh-golden.sh");
    const render::Image want = render::decode_png(golden), got = render::decode_png(png);
    REQUIRE(got.width == want.width);
    REQUIRE(got.height == want.height);
    std::size_t differing = 0;
    for (std::size_t p = 0; p < want.rgba.size(); p += 4) {
        int worst = 0;
        for (int c = 0; c < 4; ++c) worst = std::max(worst, std::abs(int(want.rgba[p + c]) - int(got.rgba[p + c])));
        differing += worst > 16;
    }
    const double fraction = double(differing) / double(want.rgba.size() / 4);
    CAPTURE(name);
    CHECK(fraction <= 0.005);
}

// How a golden CSV's numbers may differ, stated in its first line:
//     # tolerance: relative R; absolute floors: column=F,column=F,…
// two values agree when |a − b| ≤ max(R max(|a|, |b|), F of their column). The floors are
// chosen per column, far below the column's values (a kinetic-energy ratio of 1e-20 is
// checked to 1e-30, not to 1e-6 as one absolute tolerance for every column would).
struct CsvTolerance {
    double relative = 0.0;
    std::map<std::string, double> floors;  // column -> absolute floor; every numeric column has one
};

std::vector<std::string> fields(const std::string& line) {
    std::vector<std::string> out;
    std::istringstream in(line);
    for (std::string f; std::getline(in, f, ',');) out.push_back(f);
    if (!line.empty() && line.back() == ',') out.emplace_back();
    return out;
}

std::string tolerance_line(const CsvTolerance& t) {
    std::ostringstream line;
    line << "# tolerance: relative " << t.relative << "; absolute floors: ";
    const char* comma = "";
    for (const auto& [column, floor] : t.floors) {
        line << comma << column << '=' << floor;
        comma = ",";
    }
    return line.str();
}

CsvTolerance parse_tolerance(const std::string& line, const std::string& file) {
    const std::string head = "# tolerance: relative ", middle = "; absolute floors: ";
    const std::size_t at = line.find(middle);
    if (line.rfind(head, 0) != 0 || at == std::string::npos)
        throw std::runtime_error(file + ": line 1: expected '" + head + "R" + middle + "column=F,…'");
    CsvTolerance t;
    t.relative = std::stod(line.substr(head.size(), at - head.size()));
    for (const std::string& entry : fields(line.substr(at + middle.size()))) {
        const std::size_t eq = entry.find('=');
        t.floors[entry.substr(0, eq)] = std::stod(entry.substr(eq + 1));
    }
    return t;
}

// `csv` against the golden `name` column by column, within the golden's stated tolerance; a
// row or column more or less, a text field that differs or a numeric column without a floor fails.
// Updating writes `tolerance` as the golden's first line.
void check_csv(const std::string& name, const std::string& csv, const CsvTolerance& tolerance) {
    const std::string path = golden_dir + name;
    if (updating()) {
        std::ofstream(path, std::ios::binary) << tolerance_line(tolerance) << '\n' << csv;
        return;
    }
    std::istringstream want(read(path)), got(csv);
    std::string a, b;
    REQUIRE(std::getline(want, a));
    const CsvTolerance stated = parse_tolerance(a, path);
    REQUIRE(std::getline(want, a));
    REQUIRE(std::getline(got, b));
    REQUIRE(a == b);  // the header
    const std::vector<std::string> columns = fields(a);
    std::size_t lines = 1;
    while (std::getline(want, a)) {
        REQUIRE(std::getline(got, b));
        ++lines;
        const std::vector<std::string> x = fields(a), y = fields(b);
        CAPTURE(lines);
        REQUIRE(x.size() == columns.size());
        REQUIRE(y.size() == x.size());
        for (std::size_t k = 0; k < x.size(); ++k) {
            char* end_x = nullptr;
            char* end_y = nullptr;
            const double vx = std::strtod(x[k].c_str(), &end_x), vy = std::strtod(y[k].c_str(), &end_y);
            CAPTURE(columns[k]);
            if (x[k].empty() || end_x == x[k].c_str() || *end_x != '\0') {
                CHECK(x[k] == y[k]);  // a text field (mode, events, control)
                continue;
            }
            const auto floor = stated.floors.find(columns[k]);
            REQUIRE_MESSAGE(floor != stated.floors.end(), path << " states no floor for column " << columns[k]);
            REQUIRE(*end_y == '\0');
            CHECK(std::abs(vx - vy) <= std::max(stated.relative * std::max(std::abs(vx), std::abs(vy)), floor->second));
        }
    }
    CHECK_FALSE(std::getline(got, b));
    CHECK(lines > 10);
}

workbench::Scenario small_lattice() {
    return test::preset("kimachi-sandstone-regular-traction",
                        {"specimen.columns=10", "specimen.rows=20", "output.record_every=20", "test.max_strain=2.5e-3"});
}

render::PlotSpec sample_plot() {
    render::PlotSpec plot;
    plot.title = "snapshot: σ–ε with legend, marker and level";
    plot.x_label = "strain (‰)";
    plot.y_label = "stress (MPa)";
    for (int s = 0; s < 3; ++s) {
        render::Series series;
        series.label = "curve " + std::to_string(s);
        series.color = render::series_color(std::size_t(s));
        for (int k = 0; k <= 100; ++k) {
            const double x = 0.02 * k;
            series.x.push_back(x);
            series.y.push_back((1.0 + 0.5 * s) * std::min(x, 1.0) * (x > 1.0 ? std::exp(-(x - 1.0) * (2 + s)) : 1.0));
        }
        plot.series.push_back(series);
    }
    plot.markers.push_back({1.0, 2.0, "peak"});
    plot.levels.push_back({1.5, "laboratory"});
    return plot;
}

}  // namespace

TEST_SUITE_BEGIN("snapshot");

TEST_CASE("snapshot: a run frame of a 10 x 20 lattice after its crack – 640 x 480") {
    const workbench::Scenario s = small_lattice();
    workbench::BuiltSpecimen b = workbench::build_specimen(s, 0);
    const sim::UniaxialResult r = sim::run_uniaxial(b.assembly, s.material.contact, s.solver.explicit_settings, s.test.uniaxial, b.frame);
    REQUIRE(r.rows.back().broken_tension > 0);
    render::Canvas canvas(640, 480);
    render::PackingStyle style;
    style.magnification = 20;
    const std::string png = render::encode_png(workbench::render_frame(canvas, s, sim::ShownPacking(b.assembly), r.rows, r.rows.back(), style));
    check_image("frame_lattice_10x20.png", png);
    // The same render twice is byte-identical.
    CHECK(render::encode_png(workbench::render_frame(canvas, s, sim::ShownPacking(b.assembly), r.rows, r.rows.back(), style)) == png);
}

TEST_CASE("snapshot: a curve plot and a shaded map – 640 x 480") {
    render::Canvas canvas(640, 480);
    ImDrawList* list = canvas.begin();
    render::draw_plot(list, canvas.fonts(), ImVec2(0, 0), ImVec2(640, 480), sample_plot());
    check_image("plot.png", render::encode_png(canvas.finish()));

    render::MapSpec map;
    map.title = "snapshot: H(α, b)";
    map.x_label = "α (‰)";
    map.y_label = "b (MPa)";
    map.value_label = "H (MPa)";
    map.nx = 40;
    map.ny = 30;
    map.x_min = 0;
    map.x_max = 4;
    map.y_min = 1;
    map.y_max = 4;
    for (int j = 0; j < map.ny; ++j)
        for (int i = 0; i < map.nx; ++i) map.values.push_back(-(1.0 + j / 10.0) * (1.0 - std::exp(-i / 8.0)));
    list = canvas.begin();
    render::draw_map(list, canvas.fonts(), ImVec2(0, 0), ImVec2(640, 480), map);
    check_image("map.png", render::encode_png(canvas.finish()));
}

// A peak at the curve's end sits at the axes' right edge: its label, drawn up and to the right,
// was cut off by the frame (seen in an implicit Akiyoshi compression's curve.png).
TEST_CASE("plots: a marker's label at the axes' top-right corner is drawn whole, clear of the frame") {
    const auto red_pixels = [](double x, double y, const std::string& label) {
        render::PlotSpec plot = sample_plot();
        plot.markers = {{x, y, label}};
        render::Canvas canvas(640, 480);
        render::draw_plot(canvas.begin(), canvas.fonts(), ImVec2(0, 0), ImVec2(640, 480), plot);
        const render::Image image = canvas.finish();
        long red = 0;  // the marker's colour (214, 39, 40), its anti-aliased edges on white included
        for (std::size_t p = 0; p + 3 < image.rgba.size(); p += 4)
            red += image.rgba[p] > 120 && image.rgba[p] > image.rgba[p + 1] + 60 && image.rgba[p] > image.rgba[p + 2] + 60;
        return red;
    };
    const std::string label = "peak 66.4 MPa";
    // The label's own pixels: with it, less without it (the dot), mid-plot and at the corner.
    const long inside = red_pixels(1.0, 1.0, label) - red_pixels(1.0, 1.0, ""), corner = red_pixels(2.0, 2.0, label) - red_pixels(2.0, 2.0, "");
    MESSAGE("label pixels: mid-plot " << inside << ", at the corner " << corner);
    REQUIRE(inside > 20);
    CHECK(corner > 0.8 * double(inside));
}

TEST_CASE("snapshot: curves as CSV – the micromodel within 1e-9 and a lattice run within 1e-6, column by column") {
    // Floors (what a column may differ by near zero) far below each column's scale: strains
    // ~1e-3, stresses ~1e6 Pa, ratios down to 1e-20, counts exact.
    workbench::Scenario micro = test::preset("kimachi-sandstone-micro-traction", {"output.record_every=50"});
    CsvTolerance micro_tolerance{1e-9, {}};
    for (const char* exact : {"step", "unstable", "curve"}) micro_tolerance.floors[exact] = 0.0;
    for (const char* strain : {"time_s", "strain", "normal_strain", "tangential_strain", "normal_plastic_strain", "tangential_plastic_strain",
                               "alpha_tension", "alpha_compression", "alpha_shear"})
        micro_tolerance.floors[strain] = 1e-18;
    for (const char* stress : {"stress_pa", "normal_stress_pa", "tangential_stress_pa", "tangent_pa"}) micro_tolerance.floors[stress] = 1e-6;
    check_csv("curve_kimachi_micro.csv", workbench::micro_curve_csv(micro, workbench::run_micro(micro)), micro_tolerance);

    const workbench::Scenario lattice = small_lattice();
    const workbench::AssemblyRun run = workbench::run_assembly(lattice);
    CsvTolerance lattice_tolerance{1e-6, {}};
    for (const char* exact : {"step", "yielded", "softened", "broken_tension", "broken_shear", "reclosed", "configuration", "newton_iterations",
                              "unstable_contacts"})
        lattice_tolerance.floors[exact] = 0.0;
    for (const char* strain : {"time_s", "strain", "lateral_strain", "volumetric_strain"}) lattice_tolerance.floors[strain] = 1e-15;
    for (const char* stress : {"stress_pa", "confining_stress_pa"}) lattice_tolerance.floors[stress] = 1e-3;
    lattice_tolerance.floors["kinetic_energy_ratio"] = 1e-30;
    lattice_tolerance.floors["unbalanced_force_ratio"] = 1e-18;
    check_csv("curve_lattice_10x20.csv", workbench::assembly_curve_csv(run), lattice_tolerance);
}

TEST_CASE("snapshot: a scripted workbench session – frame by frame – a bad command is reported and the session goes on") {
    const std::filesystem::path frames = std::filesystem::temp_directory_path() / ("rockdem-session-" + std::to_string(::getpid()));
    std::filesystem::remove_all(frames);
    std::ostringstream out, err;
    workbench::Session session(frames, out, err);
    CHECK(session.execute("load " + test::preset_path("kimachi-sandstone-regular-traction")));
    std::ifstream script(std::string(ROCKDEM_SOURCE_DIR) + "/tests/data/session.txt");
    int commands = 1;
    for (std::string line; std::getline(script, line);) {
        REQUIRE(session.execute(line));
        commands += line.find_first_not_of(" \t") != std::string::npos && line[line.find_first_not_of(" \t")] != '#';
    }
    CHECK(session.errors() == 1);
    CHECK(err.str().find("unknown command \"stpe\" (did you mean \"step\"?)") != std::string::npos);
    CHECK(std::distance(std::filesystem::directory_iterator(frames), std::filesystem::directory_iterator{}) == commands);
    CHECK(out.str().find(session.last_frame().string()) != std::string::npos);
    check_image("session_last_frame.png", read(session.last_frame().string()));
    CHECK_FALSE(session.execute("quit"));
    std::filesystem::remove_all(frames);
}

TEST_CASE("plots take any number of points: a 10^6-row curve is drawn with its one-point spike – the same bytes twice") {
    render::PlotSpec plot;
    plot.title = "10^6 rows";
    render::Series s;
    s.color = IM_COL32(200, 0, 200, 255);
    const int n = 1000000;
    for (int k = 0; k < n; ++k) {
        s.x.push_back(double(k) / n);
        s.y.push_back(k == 600000 ? 3.0 : k > 800000 ? 0.2 : double(k) / n);  // a ramp, a one-point spike, a drop
    }
    plot.series.push_back(s);
    render::Canvas canvas(640, 480);
    const auto draw = [&] {
        ImDrawList* list = canvas.begin();
        render::draw_plot(list, canvas.fonts(), ImVec2(0, 0), ImVec2(640, 480), plot);
        return canvas.finish();
    };
    const render::Image image = draw();
    CHECK(render::encode_png(draw()) == render::encode_png(image));
    // The rows the curve's colour reaches: the ramp alone spans a third of the height, the spike all of it.
    int top = image.height, bottom = -1;
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) {
            const std::uint8_t* p = &image.rgba[4 * (std::size_t(y) * std::size_t(image.width) + std::size_t(x))];
            if (p[0] > 150 && p[1] < 60 && p[2] > 150) {
                top = std::min(top, y);
                bottom = std::max(bottom, y);
            }
        }
    CHECK(bottom - top > int(0.6 * image.height));
}

TEST_SUITE_END();
