# SIFT features of one image, computed once per frame by the FeatureExtractor.
Header header               # the image's stamp and frame
uint32 image_width
uint32 image_height
Keypoint[] keypoints
uint32 descriptor_size      # 128 for SIFT
float32[] descriptors       # row-major, keypoints.size() x descriptor_size
float64 processing_ms      # SIFT and conversion time of this frame
float64 sift_ms            # of which OpenCV's bare detectAndCompute
uint32 workers             # SIFT workers of the extractor: how many frames it SIFTs at once at most
