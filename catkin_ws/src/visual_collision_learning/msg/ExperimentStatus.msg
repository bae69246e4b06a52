# Progress of the experiment driver, latched on experiment/status.
Header header
string[] phases        # every phase of this run, in order
string phase           # the phase this message is about
uint32 index           # probes done in this phase
uint32 total           # probes planned in this phase
bool phase_done
bool experiment_done
float64 phase_wall_s   # wall time of the phase so far [s]
uint32 commands        # motor commands sent in this phase
uint32 seed
uint32 probe_id       # command id of the probe just done (0: none); the evaluator scores probes only
