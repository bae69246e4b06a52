# The collision learner's learning turned on or off (collision_learner/learning), with the last command it had
# processed then: a re-run of a recorded run (offline.launch) switches at the same command.
Header header
bool learning
uint32 after_id   # the switch applies from the first command after this one (0: before any)
