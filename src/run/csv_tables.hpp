// Every CSV table a run writes, one place for their formats (docs/outputs.md): metrics.csv from the
// metrics rows, contacts.csv from Box2D's contact events, violations.csv from the safety envelope's
// intervals and stalls.csv from the stalls. The engine keeps the events; these turn them into lines.
#pragma once

#include <string>
#include <vector>

#include "engine/contacts.hpp"
#include "engine/metrics.hpp"
#include "engine/safety.hpp"

namespace tubeswarm {

struct State;

// Appends the shortest text that reads back to the same double (byte-identical and lossless), or nan.
void append_number(std::string& out, double v);

// The header of metrics.csv, in column order; a controller that estimates adds kEstimateColumns.
extern const char* const kMetricsColumns;
extern const char* const kEstimateColumns;
std::string metrics_columns(bool estimates, size_t sections = 0, bool inflow = false);
// The columns of the state's run: its controller's, its arrivals' and its sections'.
std::string metrics_columns(const State& state);
// metrics.csv as text: the header, then one line per row; undefined values (no pair of robots) as nan.
std::string metrics_csv(const std::vector<MetricsRow>& rows);
// The lines of metrics.csv after its header, one per row.
std::string metrics_csv_rows(const std::vector<MetricsRow>& rows);

// contacts.csv as text: a header, then one line per begin or end, in the order they happened.
extern const char* const kContactColumns;
std::string contacts_csv(const std::vector<ContactEvent>& events);
std::string contacts_csv_rows(const std::vector<ContactEvent>& events);

// stalls.csv as text: a header, then one line per stall (a run writes them as they end, then those going on).
extern const char* const kStallColumns;
std::string stalls_csv(const std::vector<Stall>& stalls);
std::string stalls_csv_rows(const std::vector<Stall>& stalls);

// violations.csv as text: a header, then one line per interval (a run writes them as they close, then the
// open ones in the order they began).
extern const char* const kViolationColumns;
std::string violations_csv(const std::vector<EnvelopeEvent>& events);
std::string violations_csv_rows(const std::vector<EnvelopeEvent>& events);

}  // namespace tubeswarm
