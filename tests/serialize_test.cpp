// Binary state files (sim/support/serialize.h): fields round-trip bit for bit in a fixed
// little-endian layout, every read is checked against what is left, and a sealed file that is
// truncated, of another kind or version, or has any one byte changed is refused.
#include "sim/support/serialize.h"

#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

using namespace rockdem::sim;

namespace {

enum class Colour : std::uint8_t { red = 3, blue = 200 };

}  // namespace

TEST_SUITE_BEGIN("unit");

// The published FNV-1a 64 test vectors: a changed hash would make every existing state file unreadable.
TEST_CASE("fnv1a matches the reference values") {
    CHECK(fnv1a("") == 0xcbf29ce484222325ull);
    CHECK(fnv1a("a") == 0xaf63dc4c8601ec8cull);
    CHECK(fnv1a("foobar") == 0x85944171f73967e8ull);
}

// Every kind of field comes back as written (NaN, −0 and 1e-300 included), in order, and the reader ends done.
TEST_CASE("ByteWriter and ByteReader round-trip every kind of field") {
    ByteWriter out;
    out.put(std::int32_t(-7));
    out.put(std::uint64_t(0xfedcba9876543210ull));
    out.put(-0.0);
    out.put(std::numeric_limits<double>::quiet_NaN());
    out.put(true);
    out.put(Colour::blue);
    out.put(std::vector<double>{1.5, -2.25, 1e-300});
    out.put(std::vector<std::int32_t>{});
    out.put(std::string_view("state\0file", 10));
    CHECK(out.bytes().size() == 4 + 8 + 8 + 8 + 1 + 1 + (8 + 24) + 8 + (8 + 10));
    ByteReader in(out.bytes());
    CHECK(in.get<std::int32_t>() == -7);
    CHECK(in.get<std::uint64_t>() == 0xfedcba9876543210ull);
    CHECK(std::signbit(in.get<double>()));
    CHECK(std::isnan(in.get<double>()));
    CHECK(in.get<bool>());
    Colour colour{};
    in.get(colour);
    CHECK(colour == Colour::blue);
    std::vector<double> values;
    in.get(values);
    CHECK(values == std::vector<double>{1.5, -2.25, 1e-300});
    std::vector<std::int32_t> none{1, 2};
    in.get(none);
    CHECK(none.empty());
    CHECK_FALSE(in.done());
    std::string text;
    in.get(text);
    CHECK(text == std::string("state\0file", 10));
    CHECK(in.done());
    CHECK_THROWS_AS(in.get<std::uint8_t>(), StateFileError);  // nothing left
}

// The layout is little-endian field by field; a count longer than what is left is refused before any allocation.
TEST_CASE("byte layout and checked counts") {
    ByteWriter out;
    out.put(std::uint32_t(0x01020304));
    CHECK(out.bytes() == std::string("\x04\x03\x02\x01", 4));
    ByteWriter list;
    list.put(std::uint64_t(3));  // promises 3 doubles, holds 2
    list.put(1.0);
    list.put(2.0);
    ByteReader in(list.bytes());
    std::vector<double> values;
    CHECK_THROWS_AS(in.get(values), StateFileError);
    const std::string all_ones(8, '\xff');  // 2^64 − 1 items (a reader views its bytes: they must outlive it)
    ByteReader huge(all_ones);
    std::string text;
    CHECK_THROWS_AS(huge.get(text), StateFileError);
    const std::string three(3, '\0');
    ByteReader short_field(three);
    CHECK_THROWS_AS(short_field.get<std::uint32_t>(), StateFileError);
}

// The envelope: 8-byte magic, u32 version, u64 size, u64 FNV-1a, payload; unseal gives the payload back.
TEST_CASE("seal lays out the header and unseal returns the payload") {
    const std::string payload = "some state bytes";
    const std::string file = seal("RDSTATE", 7, payload);
    REQUIRE(file.size() == 28 + payload.size());
    CHECK(file.substr(0, 8) == std::string("RDSTATE\0", 8));  // a shorter magic is padded with NULs
    ByteReader header(std::string_view(file).substr(8, 20));
    CHECK(header.get<std::uint32_t>() == 7u);
    CHECK(header.get<std::uint64_t>() == payload.size());
    CHECK(header.get<std::uint64_t>() == fnv1a(payload));
    CHECK(unseal("RDSTATE", 7, file) == payload);
    CHECK(unseal("EMPTY", 1, seal("EMPTY", 1, "")).empty());
}

// Refused: any one flipped byte (header or payload), any truncation, an appended byte, another magic or version.
TEST_CASE("unseal refuses a changed, truncated, extended, other-kind or other-version file") {
    const std::string file = seal("CHECKPNT", 3, std::string("\x00\x01payload\xff", 10));
    for (std::size_t k = 0; k < file.size(); ++k) {
        std::string bad = file;
        bad[k] = char(bad[k] ^ 0x10);
        CHECK_THROWS_AS(unseal("CHECKPNT", 3, bad), StateFileError);
    }
    for (std::size_t n = 0; n < file.size(); ++n) CHECK_THROWS_AS(unseal("CHECKPNT", 3, file.substr(0, n)), StateFileError);
    CHECK_THROWS_AS(unseal("CHECKPNT", 3, file + "x"), StateFileError);
    CHECK_THROWS_AS(unseal("CHECKPNX", 3, file), StateFileError);
    CHECK_THROWS_WITH_AS(unseal("CHECKPNT", 4, file), doctest::Contains("version 3"), StateFileError);
}

TEST_SUITE_END();
