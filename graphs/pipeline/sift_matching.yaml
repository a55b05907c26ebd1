# The matching stage of graphs/pipeline/collision_avoidance.yaml as in the thesis (4.2.1): SIFT
# keypoints and descriptors of each key image, matched against the previous key image's by the
# ratio test and back-matching. Key images in, matches (with both key images' poses) out.
graph: sift_matching
inputs:
  key_image: sift/key_image
outputs:
  matches: matcher/matches
nodes:
  sift:
    type: sift
    params: {max_features: 1000}
    latency: 0.045
  matcher:
    type: matcher
    inputs: {features: sift/features}
    latency: 0.003
