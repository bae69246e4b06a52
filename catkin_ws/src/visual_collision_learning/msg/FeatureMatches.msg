# The descriptor matches one matcher accepted between the frame before and the frame after a command.
# For evaluation and debugging; the body itself is on `body`.
Header header          # stamp and frame of the after image
uint32 id              # the command's id
string matcher         # plain, ratio, mutual, ratio_mutual
time before_stamp      # stamp of the before image
uint32[] before_indices   # into the before FeatureFrame
uint32[] after_indices    # into the after FeatureFrame, same order
