# The collision learner's view of one command (paper Sec. 3.3, Fig. 5): the state-transition models'
# predictions against the observed body, which model is responsible, and the collision-relevant features
# recognised in the image after the command. From images, features, body observations and steps only.
Header header                 # stamp and frame of the image after the command
uint32 id                     # the command's id
bool assessed                 # false: no transition assessed (a repositioning move, no body position yet)
string[] model_names          # e.g. jacobian (Eq. 5), static (Eq. 6); models are created as needed
float64[] model_errors_px     # |x_hat_i - x_observed| per model [px]
float64[] responsibilities    # soft-max of the errors, sum 1
uint32 responsible_model      # index into model_names
bool blocked                  # vision says: the command should have moved the body visibly and it did not
float64[2] predicted_motion_px  # J(q) dq
float64[2] observed_motion_px   # x(t + dt) - x(t)
bool joints_moved             # beside it, for checking: the joint readings moved as commanded
geometry_msgs/Point body_position  # x(t + dt) [px], as the learner tracks it
bool emerged_counted          # the frames were compared: a step that memorises, one whose frames were matched anyway
                              # (body from the matches), or emerged_every_step; when false, emerged and
                              # noise_filtered are 0 without meaning
uint32 emerged                # keypoints of the after-frame that matched nothing before
uint32 noise_filtered         # of those, dropped as noise (noise-feature store) or by the spatial gate
uint32 memorised              # of those, added to the memory (learning on, static model responsible)
uint32 memory_size
string recognizer             # the default recogniser
bool collision                # the default recogniser found collision-relevant features
geometry_msgs/Point[] collision_features  # where [px], z = 0
string[] recognizer_names     # every recogniser that ran, the default first
bool[] recognizer_collision   # its verdict, same order
float64[] recognizer_score    # its evidence, same order, larger is stronger: paper and consistent, the keypoints that
                              # count; geometric, contact_distance_m less the body's distance to the contact locus [m]
                              # (-inf when it could not tell: no geometry, body, depth or pose). A field added in this
                              # version: older bags lack it
float64 processing_ms
