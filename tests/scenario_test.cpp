#include "workbench/scenario.h"

#include "paper_sets.h"
#include "workbench/preset_reader.h"

#include <doctest/doctest.h>

#include <filesystem>

using namespace rockdem;

TEST_CASE("every bundled preset validates") {
    int count = 0;
    for (const auto& entry : std::filesystem::directory_iterator(std::string(ROCKDEM_SOURCE_DIR) + "/presets")) {
        if (entry.path().extension() != ".json") continue;
        CAPTURE(entry.path().string());
        CHECK_NOTHROW(workbench::load_scenario(entry.path().string()));
        ++count;
    }
    CHECK(count >= 5);
}
