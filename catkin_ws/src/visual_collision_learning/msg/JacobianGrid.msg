# The image-Jacobian grid over joint space (paper Sec. 3.2): J maps a joint displacement [rad] to the
# body's image displacement [px]. Cell (i, j) sits at q = q_min + (i, j) * (q_max - q_min) / (n - 1).
Header header
string source               # batch (least squares per cell) or online (batch refined by Broyden updates)
uint32 n1
uint32 n2
float64[2] q_min            # rad
float64[2] q_max            # rad
float64[] J                 # 4 per cell, row-major (J00 J01 J10 J11) [px/rad]; cell index i * n2 + j; NaN if invalid
uint8[] valid               # 1 valid, 0 invalid (too few samples, rank-deficient Q, ...)
float64[] residual_rms_px
uint32[] samples
float64[] condition         # of Q
