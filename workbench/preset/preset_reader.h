// Reading a preset's JSON with the path of every field, so that each refusal names the
// file, the JSON path, what was expected and what was found (architecture.md, "Contracts").
#pragma once

#include <nlohmann/json.hpp>

#include <limits>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace rockdem::workbench {

class PresetError : public std::runtime_error {
public:
    PresetError(const std::string& file, const std::string& path, const std::string& message);
    const std::string& file() const { return file_; }
    const std::string& path() const { return path_; }
    const std::string& message() const { return message_; }

private:
    std::string file_, path_, message_;
};

struct Range {
    double min = -std::numeric_limits<double>::infinity();
    double max = std::numeric_limits<double>::infinity();
    bool min_exclusive = false;
    bool max_exclusive = false;
    const char* unit = "";

    static Range positive(const char* unit) { return {0.0, std::numeric_limits<double>::infinity(), true, false, unit}; }
    static Range non_negative(const char* unit) { return {0.0, std::numeric_limits<double>::infinity(), false, false, unit}; }
    static Range any(const char* unit) { return {-std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(), false, false, unit}; }
    static Range between(double lo, double hi, const char* unit) { return {lo, hi, false, false, unit}; }
    std::string describe() const;
    bool contains(double v) const;
};

// A view of one JSON object at a path. Every key read is remembered; finish() refuses the
// keys nobody read, suggesting the nearest known name.
class ObjectReader {
public:
    ObjectReader(const std::string& file, const nlohmann::json& object, std::string path);

    double number(const std::string& key, const Range& range) const;
    double number_or(const std::string& key, double fallback, const Range& range) const;
    long long integer_or(const std::string& key, long long fallback, long long min, long long max) const;
    bool boolean_or(const std::string& key, bool fallback) const;
    std::string text(const std::string& key) const;
    std::string text_or(const std::string& key, const std::string& fallback) const;
    std::string choice(const std::string& key, const std::vector<std::string>& allowed) const;
    std::string choice_or(const std::string& key, const std::vector<std::string>& allowed, const std::string& fallback) const;
    std::vector<double> numbers_or(const std::string& key, const Range& range) const;
    ObjectReader object(const std::string& key) const;
    // The objects of an array field, each with its own path ("key[i]").
    std::vector<ObjectReader> objects(const std::string& key) const;
    bool has(const std::string& key) const;
    const nlohmann::json& raw(const std::string& key) const;  // for fields read elsewhere
    const nlohmann::json& raw_object() const { return object_; }
    std::string path_of(const std::string& key) const;
    const std::string& file() const { return file_; }
    [[noreturn]] void fail(const std::string& key, const std::string& message) const;

    void finish() const;

private:
    const nlohmann::json& field(const std::string& key) const;
    double checked_number(const nlohmann::json& value, const std::string& path, const Range& range) const;

    const std::string& file_;
    const nlohmann::json& object_;
    std::string path_;
    mutable std::set<std::string> read_;
};

// The JSON of `text` (from `file`), refusing malformed text and nesting deeper than 64 levels
// with the place; the text of a file (PresetError "cannot open <what>").
nlohmann::json parse_json(const std::string& file, const std::string& text);
std::string read_text_file(const std::string& file, const std::string& what);

std::string describe_json(const nlohmann::json& value);   // "the string \"abc\"", "the number 3" …
std::string nearest_name(const std::string& name, const std::vector<std::string>& known);  // "" if none close

}  // namespace rockdem::workbench
