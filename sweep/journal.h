// The sweep's output folder and its journal of finished points, what makes a
// sweep resumable:
//   DIR/sweep-spec.txt   the spec's canonical text (sweep/spec.h) and hash
//   DIR/points/P.point   one file per finished point (P: its index, 6
//                        digits), written to a temporary name and renamed,
//                        so a kill mid-write loses only the running point
//   DIR/results.csv, results.json, timings.csv  written at the end
// A folder journalled for another spec is refused, naming what differs,
// unless the caller restarts it (which deletes only the files above).
// Resuming assumes the same vpsim build: the journal records the spec, not
// the simulator's version.
#ifndef VPSIM_SWEEP_JOURNAL_H_
#define VPSIM_SWEEP_JOURNAL_H_

#include <string>

#include "core/status.h"

namespace vpsim::sweep {

// Creates DIR and DIR/points, or checks that DIR was journalled for this
// canonical text; with `restart`, first deletes the journal and results.
Status PrepareJournal(const std::string& dir, const std::string& canonical_text,
                      bool restart);

std::string PointJournalPath(const std::string& dir, int index);

// Writes `text` to path.tmp.PID and renames it to path.
Status WriteFileAtomically(const std::string& path, const std::string& text);
// False when the file does not exist; an error when it cannot be read.
Status ReadFileIfExists(const std::string& path, std::string* text,
                        bool* exists);

}  // namespace vpsim::sweep

#endif  // VPSIM_SWEEP_JOURNAL_H_
