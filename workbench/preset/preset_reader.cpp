#include "workbench/preset/preset_reader.h"

#include "workbench/system/formatting.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace rockdem::workbench {

using nlohmann::json;

PresetError::PresetError(const std::string& file, const std::string& path, const std::string& message)
    : std::runtime_error(file + (path.empty() ? "" : ": " + path) + ": " + message), file_(file), path_(path), message_(message) {}

namespace {

std::size_t edit_distance(const std::string& a, const std::string& b) {
    std::vector<std::size_t> row(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
        std::size_t diagonal = row[0];
        row[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j) {
            const std::size_t above = row[j];
            row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
            diagonal = above;
        }
    }
    return row[b.size()];
}

}  // namespace

std::string Range::describe() const {
    std::string unit_text = *unit ? std::string(" ") + unit : std::string();
    const bool has_min = std::isfinite(min), has_max = std::isfinite(max);
    if (has_min && has_max)
        return std::string("a number in ") + (min_exclusive ? "(" : "[") + format_number(min, "%.6g") + ", " + format_number(max, "%.6g") +
               (max_exclusive ? ")" : "]") + unit_text;
    if (has_min) return std::string("a number ") + (min_exclusive ? "> " : ">= ") + format_number(min, "%.6g") + unit_text;
    if (has_max) return std::string("a number ") + (max_exclusive ? "< " : "<= ") + format_number(max, "%.6g") + unit_text;
    return "a finite number" + unit_text;
}

bool Range::contains(double v) const {
    if (min_exclusive ? v <= min : v < min) return false;
    if (max_exclusive ? v >= max : v > max) return false;
    return true;
}

std::string describe_json(const nlohmann::json& value) {
    switch (value.type()) {
    case nlohmann::json::value_t::null: return "null";
    case nlohmann::json::value_t::boolean: return std::string("the boolean ") + (value.get<bool>() ? "true" : "false");
    case nlohmann::json::value_t::string: return "the string " + value.dump();
    case nlohmann::json::value_t::array: return "an array of " + std::to_string(value.size());
    case nlohmann::json::value_t::object: return "an object";
    default: return "the number " + value.dump();
    }
}

std::string nearest_name(const std::string& name, const std::vector<std::string>& known) {
    std::string best;
    std::size_t best_distance = std::max<std::size_t>(2, name.size() / 3) + 1;
    for (const std::string& k : known) {
        const std::size_t d = edit_distance(name, k);
        if (d < best_distance) {
            best_distance = d;
            best = k;
        }
    }
    return best;
}

ObjectReader::ObjectReader(const std::string& file, const nlohmann::json& object, std::string path)
    : file_(file), object_(object), path_(std::move(path)) {
    if (!object_.is_object()) throw PresetError(file_, path_.empty() ? "(top level)" : path_,
                                                "expected an object, found " + describe_json(object_));
}

std::string ObjectReader::path_of(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

void ObjectReader::fail(const std::string& key, const std::string& message) const {
    throw PresetError(file_, path_of(key), message);
}

bool ObjectReader::has(const std::string& key) const {
    read_.insert(key);
    return object_.contains(key);
}

const nlohmann::json& ObjectReader::field(const std::string& key) const {
    read_.insert(key);
    const auto it = object_.find(key);
    if (it == object_.end()) fail(key, "missing; expected a value here");
    return *it;
}

const nlohmann::json& ObjectReader::raw(const std::string& key) const { return field(key); }

double ObjectReader::checked_number(const nlohmann::json& value, const std::string& path, const Range& range) const {
    if (!value.is_number()) throw PresetError(file_, path, "expected " + range.describe() + ", found " + describe_json(value));
    const double v = value.get<double>();
    if (!std::isfinite(v)) throw PresetError(file_, path, "expected " + range.describe() + ", found a non-finite number");
    if (!range.contains(v)) throw PresetError(file_, path, "expected " + range.describe() + ", found " + format_number(v, "%.6g"));
    return v;
}

double ObjectReader::number(const std::string& key, const Range& range) const {
    return checked_number(field(key), path_of(key), range);
}

double ObjectReader::number_or(const std::string& key, double fallback, const Range& range) const {
    return has(key) ? number(key, range) : fallback;
}

long long ObjectReader::integer_or(const std::string& key, long long fallback, long long min, long long max) const {
    if (!has(key)) return fallback;
    const nlohmann::json& v = field(key);
    const std::string expected = "an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
    if (!v.is_number_integer()) fail(key, "expected " + expected + ", found " + describe_json(v));
    const long long n = v.get<long long>();
    if (n < min || n > max) fail(key, "expected " + expected + ", found " + std::to_string(n));
    return n;
}

bool ObjectReader::boolean_or(const std::string& key, bool fallback) const {
    if (!has(key)) return fallback;
    const nlohmann::json& v = field(key);
    if (!v.is_boolean()) fail(key, "expected true or false, found " + describe_json(v));
    return v.get<bool>();
}

std::string ObjectReader::text(const std::string& key) const {
    const nlohmann::json& v = field(key);
    if (!v.is_string()) fail(key, "expected a string, found " + describe_json(v));
    return v.get<std::string>();
}

std::string ObjectReader::text_or(const std::string& key, const std::string& fallback) const {
    return has(key) ? text(key) : fallback;
}

std::string ObjectReader::choice(const std::string& key, const std::vector<std::string>& allowed) const {
    std::string list;
    for (const std::string& a : allowed) list += (list.empty() ? "\"" : ", \"") + a + "\"";
    const nlohmann::json& v = field(key);
    if (!v.is_string()) fail(key, "expected one of " + list + ", found " + describe_json(v));
    const std::string s = v.get<std::string>();
    if (std::find(allowed.begin(), allowed.end(), s) != allowed.end()) return s;
    const std::string near = nearest_name(s, allowed);
    fail(key, "expected one of " + list + ", found \"" + s + "\"" + (near.empty() ? "" : " (did you mean \"" + near + "\"?)"));
}

std::string ObjectReader::choice_or(const std::string& key, const std::vector<std::string>& allowed,
                                    const std::string& fallback) const {
    return has(key) ? choice(key, allowed) : fallback;
}

std::vector<double> ObjectReader::numbers_or(const std::string& key, const Range& range) const {
    std::vector<double> out;
    if (!has(key)) return out;
    const nlohmann::json& v = field(key);
    if (v.is_number()) return {checked_number(v, path_of(key), range)};  // one value stands for a list of one
    if (!v.is_array()) fail(key, "expected an array of " + range.describe() + ", found " + describe_json(v));
    for (std::size_t i = 0; i < v.size(); ++i)
        out.push_back(checked_number(v[i], path_of(key) + "[" + std::to_string(i) + "]", range));
    return out;
}

ObjectReader ObjectReader::object(const std::string& key) const { return ObjectReader(file_, field(key), path_of(key)); }

std::vector<ObjectReader> ObjectReader::objects(const std::string& key) const {
    const nlohmann::json& v = field(key);
    if (!v.is_array()) fail(key, "expected an array of objects, found " + describe_json(v));
    std::vector<ObjectReader> out;
    for (std::size_t i = 0; i < v.size(); ++i) out.emplace_back(file_, v[i], path_of(key) + "[" + std::to_string(i) + "]");
    return out;
}

void ObjectReader::finish() const {
    std::vector<std::string> known(read_.begin(), read_.end());
    for (const auto& [key, value] : object_.items()) {
        if (read_.count(key)) continue;
        const std::string near = nearest_name(key, known);
        fail(key, "unknown field" + (near.empty() ? std::string() : " (did you mean \"" + path_of(near) + "\"?)"));
    }
}

namespace {

constexpr int max_nesting = 64;

// nlohmann-json has no depth limit: a deeply nested file could exhaust the stack.
void check_nesting(const std::string& file, const std::string& text) {
    int depth = 0, line = 1, column = 0;
    bool in_string = false, escaped = false;
    for (char c : text) {
        ++column;
        if (c == '\n') { ++line; column = 0; }
        if (in_string) {
            if (escaped) escaped = false;
            else if (c == '\\') escaped = true;
            else if (c == '"') in_string = false;
            continue;
        }
        if (c == '"') in_string = true;
        else if (c == '{' || c == '[') {
            if (++depth > max_nesting)
                throw PresetError(file, "", "line " + std::to_string(line) + ", column " + std::to_string(column) +
                                                ": nested deeper than " + std::to_string(max_nesting) + " levels");
        } else if (c == '}' || c == ']') --depth;
    }
}

}  // namespace

nlohmann::json parse_json(const std::string& file, const std::string& text) {
    check_nesting(file, text);
    try {
        return json::parse(text);
    } catch (const json::parse_error& e) {
        // what() reads "[json.exception.parse_error.101] parse error at line 3, column 5: …".
        std::string what = e.what();
        const std::size_t at = what.find("at line");
        throw PresetError(file, "", "not valid JSON: " + (at == std::string::npos ? what : what.substr(at)));
    } catch (const json::exception& e) {
        // e.g. "[json.exception.out_of_range.406] number overflow parsing '1e999'"
        const std::string what = e.what();
        throw PresetError(file, "", "not valid JSON: " + what.substr(what.find(']') + 2));
    }
}

std::string read_text_file(const std::string& file, const std::string& what) {
    std::ifstream in(file, std::ios::binary);
    if (!in) throw PresetError(file, "", "cannot open " + what);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

}  // namespace rockdem::workbench
