# The evaluator's ground-truth judgement of one BodyObservation (evaluation/body).
Header header          # the observation's
uint32 id              # the command's id
string matcher
bool found
bool near_link         # within near_link_px of an arm pixel
bool on_link           # on an arm pixel
float64 distance_px    # to the nearest arm pixel, -1 if none near
