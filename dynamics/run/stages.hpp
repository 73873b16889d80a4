// The stages of one step of a run, over its context (context.hpp), in the order run() calls
// them and timed into RunResult::stage_seconds by Stage (run.hpp):
//   evaluate         rates of the current state (MODEL.md §3)                     [Evaluate]
//   screen_contacts  contacts of films (contact.hpp): a contact takes the step back, is
//                    resolved (resolve_contact.hpp) and the step is taken again     [Contacts]
//   processes        side numbers at ell^2 of the state the step made; T1 and T2 one
//                    after another, each on the froth the previous one left; settle:
//                    the screen catches up on what they changed, validation after
//                    processes, side numbers at ell^2 of bubbles they brought below it
//                                                                                  [Processes]
//   numerics         a non-finite or unphysical state stops the run
//   outputs          the rows and snapshots due at this step; end: an end condition (last
//                    row, final snapshot and checkpoint); checkpoint: on schedule, on the
//                    wall budget, on a signal (then stop); progress: about once a second
//                                                                                  [Outputs]
//   advance          one step of the integrator                                    [Step]
// A stage that returns false (or Stop) has ended the run: result says how.
#pragma once

#include "dynamics/run/context.hpp"

namespace froth::stage {

void evaluate(RunContext& ctx);

enum class Screened { Go, Again, Stop };
// Go: no contact; Again: a contact was handled on the froth before the step (evaluate again
// on the new topology and step again); Stop: the run ends here.
Screened screen_contacts(RunContext& ctx);
// A method that chooses its steps (multirate, adaptive) whose last step made a state the model
// cannot evaluate (a bubble of no area, a film beyond a semicircle) takes it back, to be taken
// again at a quarter of its length; true if it did (evaluate again). A fixed-step method, a
// step already below 1e-6 of the scene's, or vertices at non-finite positions are left to
// numerics().
bool retake_shorter(RunContext& ctx);

bool processes(RunContext& ctx);
bool settle(RunContext& ctx);
bool numerics(RunContext& ctx);
// row_done: a row was written.
bool outputs(RunContext& ctx, bool& row_done);
// True: an end condition was met (the run is finished, or failed its last validation).
bool end(RunContext& ctx, bool row_done);
// True: stop (a wall budget or a signal, after its checkpoint; or a failed validation).
bool checkpoint(RunContext& ctx);
void progress(RunContext& ctx);
void advance(RunContext& ctx);

// Takes the last step back (a contact was found in the state it made).
void step_back(RunContext& ctx);

}  // namespace froth::stage
