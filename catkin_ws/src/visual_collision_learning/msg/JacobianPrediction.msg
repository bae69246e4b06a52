# One command's observed body displacement beside what the Jacobian grids predicted before learning from it.
Header header
uint32 id                   # the command's id
float64[2] q                # rad, posture before the command
float64[2] dq               # rad, the joint displacement that happened
float64[2] dx_observed      # px, the body displacement the body detector saw
float64[2] dx_batch         # px, J_batch(q) dq; NaN if the grid had no valid cell
float64[2] dx_online        # px, J_online(q) dq; NaN without online refinement
bool assigned               # the sample was used for the cell at q (q on a grid node)
