// Binary state files (checkpoints): a sealed envelope around a payload of little-endian
// fields written one by one (never a struct's raw bytes, whose padding is undefined), read
// back with every length checked (docs/architecture.md, "Checkpoints").
//
// Envelope: 8-byte magic, u32 format version, u64 payload size, u64 FNV-1a of the payload,
// then the payload. A truncated, corrupted or other-version file is refused with the reason.
#pragma once

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace rockdem::sim {

// A state file that cannot be read: truncated, corrupted, of another version or kind.
struct StateFileError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

std::uint64_t fnv1a(std::string_view bytes);

// The envelope around `payload`; `magic` is 8 characters naming the file's kind.
std::string seal(std::string_view magic, std::uint32_t version, std::string_view payload);
// The payload, once the magic, version, size and checksum are those of a whole file.
std::string unseal(std::string_view magic, std::uint32_t version, std::string_view file);

class ByteWriter {
public:
    template <class T>
        requires std::is_arithmetic_v<T> || std::is_enum_v<T>
    void put(T value) {
        char bytes[sizeof(T)];
        std::memcpy(bytes, &value, sizeof(T));
        out_.append(bytes, sizeof(T));
    }
    template <class T>
        requires std::is_arithmetic_v<T> || std::is_enum_v<T>
    void put(const std::vector<T>& values) {
        put(std::uint64_t(values.size()));
        for (T v : values) put(v);
    }
    void put(std::string_view text) {
        put(std::uint64_t(text.size()));
        out_.append(text);
    }
    const std::string& bytes() const { return out_; }

private:
    std::string out_;
};

class ByteReader {
public:
    explicit ByteReader(std::string_view bytes) : in_(bytes) {}

    template <class T>
        requires std::is_arithmetic_v<T> || std::is_enum_v<T>
    T get() {
        T value;
        std::memcpy(&value, take(sizeof(T)), sizeof(T));
        return value;
    }
    template <class T>
        requires std::is_arithmetic_v<T> || std::is_enum_v<T>
    void get(T& value) { value = get<T>(); }
    template <class T>
        requires std::is_arithmetic_v<T> || std::is_enum_v<T>
    void get(std::vector<T>& values) {
        values.resize(count(sizeof(T)));
        for (T& v : values) v = get<T>();
    }
    void get(std::string& text) {
        const std::size_t n = count(1);
        text.assign(take(n), n);
    }
    // A count of items of at least `item_bytes` each, checked against what is left.
    std::size_t count(std::size_t item_bytes);
    bool done() const { return at_ == in_.size(); }

private:
    const char* take(std::size_t n);
    std::string_view in_;
    std::size_t at_ = 0;
};

}  // namespace rockdem::sim
