# One SIFT keypoint, as OpenCV's cv::KeyPoint.
float32 x          # column [px]
float32 y          # row [px]
float32 size       # diameter of the neighbourhood [px]
float32 angle      # orientation [deg], -1 if none
float32 response
int32 octave       # OpenCV's packed octave/layer word
