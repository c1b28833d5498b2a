// A step's contact events (sim/law/contact_events.h): counted once per contact and kind, the
// lowest broken contact named, merged across threads' ranges and across the steps of a load step.
#include "sim/law/contact_events.h"

#include <doctest/doctest.h>

using namespace rockdem::sim;

namespace {

ContactOutcome outcome(std::uint32_t events, bool unstable = false) {
    ContactOutcome o;
    o.events = events;
    o.unstable = unstable;
    return o;
}

}  // namespace

TEST_SUITE_BEGIN("unit");

// A contact that yields in two branches at once counts once as yielded; a break names its contact.
TEST_CASE("step report: each kind of event counted once per contact – the lowest broken contact named") {
    StepReport r;
    CHECK(r.count(outcome(event_none), 3) == event_none);
    r.count(outcome(event_yield_tension | event_yield_shear), 4);
    r.count(outcome(event_softened_compression, true), 5);
    r.count(outcome(event_broken_shear), 9);
    r.count(outcome(event_broken_tension | event_reclosed), 7);
    r.count(outcome(event_broken_tension), -1);  // a wall contact names no break
    CHECK(r.yielded == 1);
    CHECK(r.softened == 1);
    CHECK(r.unstable == 1);
    CHECK(r.broken_tension == 2);
    CHECK(r.broken_shear == 1);
    CHECK(r.reclosed == 1);
    CHECK(r.broke());
    CHECK(r.first_broken_contact == 7);
    CHECK_FALSE(StepReport{}.broke());
}

// Threads' ranges of one step merge to the counts of one pass, whatever the order; the steps of
// one load step keep the first step's break, even where a later one broke a lower contact.
TEST_CASE("step report: ranges of one step merge in any order – later steps keep the earlier break") {
    StepReport low, high;
    low.count(outcome(event_broken_tension), 2);
    low.new_contacts = 1;
    high.count(outcome(event_broken_shear), 8);
    high.count(outcome(event_yield_compression), 9);
    StepReport a = low, b = high;
    a += high;
    b += low;
    for (const StepReport* m : {&a, &b}) {
        CHECK(m->broken_tension == 1);
        CHECK(m->broken_shear == 1);
        CHECK(m->yielded == 1);
        CHECK(m->new_contacts == 1);
        CHECK(m->first_broken_contact == 2);
    }
    StepReport load_step = high;
    load_step.then(low);
    CHECK(load_step.first_broken_contact == 8);
    CHECK(load_step.broken_tension + load_step.broken_shear == 2);
    StepReport quiet;
    quiet.then(low);
    CHECK(quiet.first_broken_contact == 2);
}

TEST_SUITE_END();
