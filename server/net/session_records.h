// The record side of a session: its World as the session store's records (db/records.h)
// — the session row, entities with how the debrief shows them, events, samples and
// final scores. Called on the simulation thread; returns plain values for the recorder.
#pragma once

#include <string>
#include <vector>

#include "db/records.h"
#include "server/range/session.h"

namespace sortie::server {

db::SessionState ToRecord(range::SessionState state);

db::SessionRecord SessionRecordOf(const range::RangeSession& session, const std::string& created_utc);
db::EntityRecord AircraftRecordOf(const range::RangeSession& session, const range::Aircraft& aircraft);
db::EntityRecord TargetRecordOf(const range::RangeSession& session, const range::Target& target);
db::EventRecord EventRecordOf(range::SessionId session, range::Event event);

// Every aircraft and target of the session at its current tick: pose (range and
// geodetic), air data, rates, throttle, the type's effectors (the rest NaN), load
// factor, health and flags; targets have no air data (NaN).
std::vector<db::SampleRecord> SampleRecordsOf(const range::RangeSession& session);

// Every shooter's score as it stands.
std::vector<db::ScoreRecord> ScoreRecordsOf(const range::RangeSession& session);

}  // namespace sortie::server
