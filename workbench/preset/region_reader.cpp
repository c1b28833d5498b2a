#include "workbench/preset/region_reader.h"

#include "workbench/system/formatting.h"
#include "render/png.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <numbers>

namespace rockdem::workbench {

using nlohmann::json;

namespace {

constexpr int curve_segments = 32;   // per Bézier curve
constexpr int circle_segments = 256;  // per full turn of an arc

// [x, y] at `path` of `value`.
sim::Point read_point(const ObjectReader& r, const std::string& key, const json& value, const std::string& where) {
    if (!value.is_array() || value.size() != 2 || !value[0].is_number() || !value[1].is_number())
        r.fail(key, where + ": expected a point [x, y] of two numbers (m), found " + describe_json(value));
    const sim::Point p{value[0].get<double>(), value[1].get<double>()};
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) r.fail(key, where + ": expected finite coordinates, found " + describe_json(value));
    return p;
}

std::vector<sim::Point> read_points(const ObjectReader& r, const std::string& key, const json& value, const std::string& where,
                                    std::size_t fewest) {
    if (!value.is_array()) r.fail(key, where + ": expected an array of points [[x, y], …], found " + describe_json(value));
    std::vector<sim::Point> points;
    for (std::size_t k = 0; k < value.size(); ++k) points.push_back(read_point(r, key, value[k], where + "[" + std::to_string(k) + "]"));
    if (points.size() < fewest)
        r.fail(key, where + ": expected " + std::to_string(fewest) + " points at least, found " + std::to_string(points.size()));
    return points;
}

// Numbers of a fixed count: [cx, cy, r], [x0, y0, x1, y1].
std::vector<double> read_numbers(const ObjectReader& r, const std::string& key, std::size_t count, const char* what) {
    const json& v = r.raw(key);
    if (!v.is_array() || v.size() != count || !std::all_of(v.begin(), v.end(), [](const json& e) { return e.is_number(); }))
        r.fail(key, std::string("expected ") + what + ", found " + describe_json(v));
    std::vector<double> numbers;
    for (const json& e : v) numbers.push_back(e.get<double>());
    if (!std::all_of(numbers.begin(), numbers.end(), [](double x) { return std::isfinite(x); }))
        r.fail(key, std::string("expected finite numbers: ") + what + ", found " + describe_json(v));
    return numbers;
}

sim::Polygon circle_of(const ObjectReader& r, const std::string& key) {
    const std::vector<double> c = read_numbers(r, key, 3, "a circle [cx, cy, r] (m)");
    if (!(c[2] > 0.0)) r.fail(key, "expected a radius > 0, found " + format_number(c[2], "%.6g"));
    return sim::circle_polygon(c[0], c[1], c[2]);
}

// An SVG path's numbers and commands, one at a time.
class PathScanner {
public:
    PathScanner(const std::string& d, const std::string& file, const std::string& path) : d_(d), file_(file), path_(path) {}

    void skip() {
        while (at_ < d_.size() && (std::isspace(static_cast<unsigned char>(d_[at_])) || d_[at_] == ',')) ++at_;
    }
    bool done() {
        skip();
        return at_ >= d_.size();
    }
    bool number_next() {
        skip();
        return at_ < d_.size() && (std::isdigit(static_cast<unsigned char>(d_[at_])) || d_[at_] == '-' || d_[at_] == '+' || d_[at_] == '.');
    }
    char command() {
        skip();
        const char c = d_[at_++];
        if (!std::strchr("MmLlHhVvCcQqAaZz", c))
            fail(std::string("'") + c + "' at character " + std::to_string(at_ - 1) +
                 " is no command rockdem reads (M, L, H, V, C, Q, A, Z, either case; S and T are not read)");
        return c;
    }
    double number() {
        skip();
        const char* begin = d_.c_str() + at_;
        char* end = nullptr;
        const double v = std::strtod(begin, &end);
        if (end == begin) fail("expected a number at character " + std::to_string(at_) + ", found '" + d_.substr(at_, 8) + "'");
        at_ += std::size_t(end - begin);
        if (!std::isfinite(v)) fail("the number at character " + std::to_string(at_) + " is not finite");
        return v;
    }
    bool flag() {
        skip();
        const char c = at_ < d_.size() ? d_[at_] : ' ';
        if (c != '0' && c != '1') fail("expected an arc flag 0 or 1 at character " + std::to_string(at_));
        ++at_;
        return c == '1';
    }
    [[noreturn]] void fail(const std::string& message) const { throw PresetError(file_, path_, "the SVG path: " + message); }

private:
    const std::string& d_;
    const std::string& file_;
    const std::string& path_;
    std::size_t at_ = 0;
};

// The arc's points after (x1, y1) to (x2, y2) (SVG 1.1, appendix F.6.5: endpoint to centre).
void arc_points(std::vector<sim::Point>& out, sim::Point from, double rx, double ry, double rotation_deg, bool large, bool sweep, sim::Point to) {
    rx = std::abs(rx);
    ry = std::abs(ry);
    if (rx == 0.0 || ry == 0.0) {
        out.push_back(to);
        return;
    }
    const double phi = rotation_deg * std::numbers::pi / 180.0, c = std::cos(phi), s = std::sin(phi);
    const double hx = 0.5 * (from.x - to.x), hy = 0.5 * (from.y - to.y);
    const double x1 = c * hx + s * hy, y1 = -s * hx + c * hy;
    const double lambda = x1 * x1 / (rx * rx) + y1 * y1 / (ry * ry);
    if (lambda > 1.0) {
        rx *= std::sqrt(lambda);
        ry *= std::sqrt(lambda);
    }
    const double num = rx * rx * ry * ry - rx * rx * y1 * y1 - ry * ry * x1 * x1, den = rx * rx * y1 * y1 + ry * ry * x1 * x1;
    const double coef = (large != sweep ? 1.0 : -1.0) * std::sqrt(std::max(0.0, den > 0.0 ? num / den : 0.0));
    const double cx1 = coef * rx * y1 / ry, cy1 = -coef * ry * x1 / rx;
    const double cx = c * cx1 - s * cy1 + 0.5 * (from.x + to.x), cy = s * cx1 + c * cy1 + 0.5 * (from.y + to.y);
    const double start = std::atan2((y1 - cy1) / ry, (x1 - cx1) / rx);
    double turn = std::atan2((-y1 - cy1) / ry, (-x1 - cx1) / rx) - start;
    if (sweep && turn < 0.0) turn += 2.0 * std::numbers::pi;
    if (!sweep && turn > 0.0) turn -= 2.0 * std::numbers::pi;
    const int n = std::max(4, int(std::ceil(std::abs(turn) / (2.0 * std::numbers::pi) * circle_segments)));
    for (int k = 1; k <= n; ++k) {
        const double t = start + turn * k / n;
        out.push_back(k == n ? to : sim::Point{c * rx * std::cos(t) - s * ry * std::sin(t) + cx, s * rx * std::cos(t) + c * ry * std::sin(t) + cy});
    }
}

sim::Raster read_mask(const ObjectReader& r, const std::string& file, double radius) {
    std::string name = r.text("mask");
    std::filesystem::path where = name;
    if (where.is_relative()) where = std::filesystem::path(file).parent_path() / where;
    const std::string bytes = read_text_file(where.string(), "the mask " + r.path_of("mask"));
    const render::PngFacts facts = render::png_facts(bytes);
    if (!facts.png) r.fail("mask", "expected a PNG picture, and " + where.string() + " is not one");
    if (facts.bits > 8)
        r.fail("mask", "expected a black-and-white PNG of 8 bits or fewer per channel, and " + where.string() + " has " + std::to_string(facts.bits));
    const render::Image image = render::decode_png(bytes);
    sim::Raster m;
    m.columns = image.width;
    m.rows = image.height;
    const double width = r.number("width", Range::positive("m"));
    m.pixel = width / double(m.columns);
    if (r.has("height")) {
        const double height = r.number("height", Range::positive("m"));
        if (std::abs(height - m.pixel * m.rows) > m.pixel)
            r.fail("height", "expected the mask's size to agree with its picture: " + std::to_string(m.columns) + " × " + std::to_string(m.rows) +
                                 " pixels " + format_number(width, "%.6g") + " m wide are " + format_number(m.pixel * m.rows, "%.6g") +
                                 " m high, found " + format_number(height, "%.6g") + " m");
    }
    if (m.pixel > radius)
        r.fail("width", "expected a mask whose pixels (" + format_number(m.pixel, "%.4g") + " m) are no larger than a disk's radius (" +
                            format_number(radius, "%.4g") + " m), so that the specimen follows it within one disk: a picture of " +
                            std::to_string(int(std::ceil(width / radius))) + " pixels across at least");
    if (r.has("origin")) {
        const sim::Point o = read_point(r, "origin", r.raw("origin"), "the origin");
        m.x0 = o.x;
        m.y0 = o.y;
    }
    m.solid.resize(std::size_t(m.columns) * std::size_t(m.rows));
    std::size_t solid = 0;
    for (std::size_t p = 0; p < m.solid.size(); ++p) {
        const std::uint8_t red = image.rgba[4 * p], green = image.rgba[4 * p + 1], blue = image.rgba[4 * p + 2], alpha = image.rgba[4 * p + 3];
        if (red != green || green != blue)
            r.fail("mask", "expected a black-and-white picture, and pixel (" + std::to_string(p % std::size_t(m.columns)) + ", " +
                               std::to_string(p / std::size_t(m.columns)) + ") of " + where.string() + " is coloured");
        m.solid[p] = alpha >= 128 && red < 128;  // black and opaque: material
        solid += m.solid[p];
    }
    if (solid == 0) r.fail("mask", "expected black pixels (the material) in " + where.string() + ", found none");
    return m;
}

}  // namespace

std::vector<sim::Polygon> svg_polygons(const std::string& d, double scale, const std::string& file, const std::string& path) {
    PathScanner scan(d, file, path);
    std::vector<sim::Polygon> polygons;
    sim::Polygon current;
    sim::Point at, start;
    const auto close = [&] {
        if (current.size() > 1 && current.back().x == current.front().x && current.back().y == current.front().y) current.pop_back();
        if (!current.empty()) polygons.push_back(current);
        current.clear();
    };
    char command = 0;
    while (!scan.done()) {
        if (!scan.number_next()) command = scan.command();
        else if (command == 0) scan.fail("expected a command (M) first");
        const bool relative = std::islower(static_cast<unsigned char>(command));
        const auto point = [&] {
            const double x = scan.number(), y = scan.number();
            return relative ? sim::Point{at.x + x, at.y + y} : sim::Point{x, y};
        };
        switch (std::toupper(static_cast<unsigned char>(command))) {
        case 'M':
            close();
            at = start = point();
            current.push_back(at);
            command = relative ? 'l' : 'L';  // pairs after a move are lines
            break;
        case 'L':
            at = point();
            current.push_back(at);
            break;
        case 'H':
            at.x = relative ? at.x + scan.number() : scan.number();
            current.push_back(at);
            break;
        case 'V':
            at.y = relative ? at.y + scan.number() : scan.number();
            current.push_back(at);
            break;
        case 'C': case 'Q': {
            const bool cubic = std::toupper(static_cast<unsigned char>(command)) == 'C';
            const sim::Point p0 = at, p1 = point(), p2 = cubic ? point() : p1, p3 = point();
            for (int k = 1; k <= curve_segments; ++k) {
                const double t = double(k) / curve_segments, u = 1.0 - t;
                current.push_back(cubic ? sim::Point{u * u * u * p0.x + 3 * u * u * t * p1.x + 3 * u * t * t * p2.x + t * t * t * p3.x,
                                                     u * u * u * p0.y + 3 * u * u * t * p1.y + 3 * u * t * t * p2.y + t * t * t * p3.y}
                                        : sim::Point{u * u * p0.x + 2 * u * t * p1.x + t * t * p3.x, u * u * p0.y + 2 * u * t * p1.y + t * t * p3.y});
            }
            at = p3;
            break;
        }
        case 'A': {
            const double rx = scan.number(), ry = scan.number(), rotation = scan.number();
            const bool large = scan.flag(), sweep = scan.flag();
            const sim::Point to = point();
            arc_points(current, at, rx, ry, rotation, large, sweep, to);
            at = to;
            break;
        }
        case 'Z':
            close();
            at = start;
            command = 0;
            break;
        }
    }
    close();
    if (polygons.empty()) scan.fail("expected a closed shape, found no points");
    for (sim::Polygon& p : polygons)
        for (sim::Point& q : p) q = {q.x * scale, -q.y * scale};
    return polygons;
}

sim::Region read_region(const ObjectReader& r, const std::string& file, double radius, bool polygon_only) {
    sim::Region region;
    const std::vector<std::string> forms = polygon_only ? std::vector<std::string>{"polygon", "circle", "rectangle"}
                                                        : std::vector<std::string>{"polygon", "circle", "rectangle", "svg", "mask"};
    std::vector<std::string> given;
    for (const std::string& form : forms)
        if (r.has(form)) given.push_back(form);
    std::string listed;
    for (const std::string& form : forms) listed += (listed.empty() ? "" : ", ") + form;
    if (given.size() != 1)
        r.fail(given.empty() ? forms.front() : given[1], "expected one shape of " + listed + ", found " + std::to_string(given.size()));
    const std::string form = given.front();
    if (form == "polygon") {
        region.outline = read_points(r, "polygon", r.raw("polygon"), "the polygon", 3);
    } else if (form == "circle") {
        region.outline = circle_of(r, "circle");
    } else if (form == "rectangle") {
        const std::vector<double> b = read_numbers(r, "rectangle", 4, "a rectangle [x0, y0, x1, y1] (m)");
        if (!(b[2] > b[0] && b[3] > b[1])) r.fail("rectangle", "expected x1 > x0 and y1 > y0, found " + describe_json(r.raw("rectangle")));
        region.outline = {{b[0], b[1]}, {b[2], b[1]}, {b[2], b[3]}, {b[0], b[3]}};
    } else if (form == "svg") {
        const double scale = r.number("scale", Range::positive("m per SVG unit"));
        std::vector<sim::Polygon> polygons = svg_polygons(r.text("svg"), scale, file, r.path_of("svg"));
        const auto largest = std::max_element(polygons.begin(), polygons.end(), [](const sim::Polygon& a, const sim::Polygon& b) {
            return std::abs(sim::signed_area(a)) < std::abs(sim::signed_area(b));
        });
        region.outline = *largest;
        for (auto p = polygons.begin(); p != polygons.end(); ++p)
            if (p != largest) region.holes.push_back(*p);
    } else {
        region.mask = read_mask(r, file, radius);
    }
    if (r.has("holes")) {
        if (polygon_only || form == "mask") r.fail("holes", polygon_only ? "expected one polygon here, without holes" : "a mask draws its own holes (white)");
        const json& holes = r.raw("holes");
        if (!holes.is_array()) r.fail("holes", "expected an array of polygons or {\"circle\": [cx, cy, r]}, found " + describe_json(holes));
        for (std::size_t k = 0; k < holes.size(); ++k) {
            const std::string where = "hole " + std::to_string(k);
            if (holes[k].is_object()) {
                const ObjectReader hole(file, holes[k], r.path_of("holes") + "[" + std::to_string(k) + "]");
                region.holes.push_back(circle_of(hole, "circle"));
                hole.finish();
            } else {
                region.holes.push_back(read_points(r, "holes", holes[k], where, 3));
            }
        }
    }
    if (const std::string defect = sim::region_defect(region); !defect.empty())
        r.fail(form, "expected a region (a simple polygon, its holes inside it and apart): " + defect);
    return region;
}

std::vector<sim::Polyline> read_polylines(const ObjectReader& r, const std::string& key) {
    const json& v = r.raw(key);
    if (!v.is_array()) r.fail(key, "expected an array of polylines [[[x, y], …], …], found " + describe_json(v));
    std::vector<sim::Polyline> lines;
    for (std::size_t k = 0; k < v.size(); ++k) lines.push_back(read_points(r, key, v[k], key + "[" + std::to_string(k) + "]", 2));
    return lines;
}

}  // namespace rockdem::workbench
