# The matching stage of graphs/pipeline/collision_avoidance.yaml as optical-flow tracks (the
# "flow" variant of docs/evaluation.md, "Beyond the thesis"): Shi-Tomasi corners of the previous
# key image tracked into the current one by pyramidal Lucas-Kanade with a forward-backward check,
# in place of SIFT and the ratio matcher. Why: on the wiry frame and the weakly textured pylon
# descriptors give too few matches between key images 0.2 m apart; a corner at a beam crossing is
# tracked without one. Key images in, matches out, as sift_matching.yaml.
graph: flow_matching
inputs:
  key_image: flow/key_image
outputs:
  matches: flow/matches
nodes:
  flow:
    type: flow_matcher
    params: {max_corners: 1000}
    latency: 0.060   # measured: p50 59.8 ms (wall clock, 2-core VM, 1000 corners)
