#include "sim/law/contact_events.h"

namespace rockdem::sim {

namespace {

std::int32_t lowest(std::int32_t a, std::int32_t b) { return a < 0 ? b : b < 0 ? a : (a < b ? a : b); }

void add_counts(StepReport& to, const StepReport& o) {
    to.yielded += o.yielded;
    to.softened += o.softened;
    to.broken_tension += o.broken_tension;
    to.broken_shear += o.broken_shear;
    to.reclosed += o.reclosed;
    to.unstable += o.unstable;
    to.new_contacts += o.new_contacts;
}

}  // namespace

StepReport& StepReport::operator+=(const StepReport& o) {
    add_counts(*this, o);
    first_broken_contact = lowest(first_broken_contact, o.first_broken_contact);
    return *this;
}

StepReport& StepReport::then(const StepReport& later) {
    add_counts(*this, later);
    if (first_broken_contact < 0) first_broken_contact = later.first_broken_contact;
    return *this;
}

}  // namespace rockdem::sim
