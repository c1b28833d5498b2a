// A run's state as bytes: every field of the assembly, the solver's and the test's state,
// written one by one (serialize.h), so a checkpoint restores the run bit for bit.
#pragma once

#include "sim/support/serialize.h"
#include "sim/lab/uniaxial_test.h"

namespace rockdem::sim {

void write(ByteWriter& out, const Assembly& a);
void read(ByteReader& in, Assembly& a);
void write(ByteWriter& out, const ViewState& v);
void read(ByteReader& in, ViewState& v);
void write(ByteWriter& out, const UniaxialResult& r);
void read(ByteReader& in, UniaxialResult& r);
void write(ByteWriter& out, const RunState& s);
void read(ByteReader& in, RunState& s);

// The bytes of a state: equal bytes, equal states (NaN fields included).
std::string state_bytes(const RunState& s);

}  // namespace rockdem::sim
