// The contact events of a step, counted the one way both solvers (and the test that sums
// their steps) use.
#pragma once

#include "sim/law/contact_law.h"

#include <cstdint>

namespace rockdem::sim {

// Counts of one step's contact events, and where the first break was.
struct StepReport {
    std::int64_t yielded = 0, softened = 0, broken_tension = 0, broken_shear = 0, reclosed = 0, unstable = 0;
    std::int32_t first_broken_contact = -1;  // the lowest index that broke this step
    std::int32_t new_contacts = 0;

    bool broke() const { return broken_tension + broken_shear > 0; }

    // Adds the events of contact `contact`'s update; returns its event flags.
    // Inline: the explicit solver counts every contact's update.
    std::uint32_t count(const ContactOutcome& update, std::int32_t contact) {
        const std::uint32_t e = update.events;
        if (e == event_none && !update.unstable) return e;
        yielded += (e & (event_yield_tension | event_yield_compression | event_yield_shear)) != 0;
        softened += (e & (event_softened_tension | event_softened_compression | event_softened_shear)) != 0;
        broken_tension += (e & event_broken_tension) != 0;
        broken_shear += (e & event_broken_shear) != 0;
        reclosed += (e & event_reclosed) != 0;
        unstable += update.unstable;
        if ((e & (event_broken_tension | event_broken_shear)) && contact >= 0 && (first_broken_contact < 0 || contact < first_broken_contact))
            first_broken_contact = contact;
        return e;
    }
    // Another part of the same step (another thread's contacts): the lowest broken index wins.
    StepReport& operator+=(const StepReport& other);
    // A later step of the same load step: its counts added, the earlier step's break kept.
    StepReport& then(const StepReport& later);
};

}  // namespace rockdem::sim
