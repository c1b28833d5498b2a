// What a packing's state shows, per disk and per contact: the fields the renderer colours and
// the VTK frames carry (one definition for both).
#pragma once

#include "sim/model/assembly.h"

#include <vector>

namespace rockdem::sim {

// A contact's state as the open-contact views show it; the numbers are the VTK `state` codes.
enum class ContactView : std::uint8_t {
    elastic = 0,
    yielding = 1,        // has yielded, not softened to zero
    softened = 2,        // a branch softened to zero
    broken_tension = 3,  // open, broken by the traction cut-off
    broken_shear = 4,    // open, broken by the tangential cut-off
    reclosed = 5,        // broken, now back in compression
    frictional = 6,      // created touching, carrying compression
    open = 7,            // created touching, not touching now
};
constexpr int contact_view_count = 8;
ContactView contact_view(const ContactState& s);
const char* contact_view_label(ContactView v);  // "elastic", "broken in tension", …

// Per disk: the Love–Weber axial stress σyy = Σ f_y l_y / (π R² t) (Pa, tension positive) and
// the damage (mean α of its contacts, all branches).
std::vector<double> disk_axial_stress(const Assembly& a);
std::vector<double> disk_damage(const Assembly& a);

}  // namespace rockdem::sim
