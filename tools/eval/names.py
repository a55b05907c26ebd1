"""Every graph file, scene file, node id and port that the evaluation and soak tools name.

The graph files may be reorganised (composed from includes, nodes renamed): then this file is the
one place to change.  Paths are relative to the repository root, where the tools run `dfg`;
scene paths are as the simulator source's `scene` parameter takes them (relative to the graph
file).
"""

# graph files
THESIS = "graphs/thesis.yaml"  # experiments 1, 2, 4: the thesis' pipeline, autonomous flight
MAIN = "graphs/collision_avoidance.yaml"  # the main job: depth filter + visual correction
THESIS_ALTITUDE = "graphs/thesis_altitude.yaml"  # the thesis chain with the altimeter (main before)
MAIN_DENSE = "graphs/dense.yaml"  # the main job's flight, depth filter without the correction
ASSISTED_DENSE = "graphs/eval_assisted_dense.yaml"  # experiment 5, depth-filter pipeline
RESPONSE = "graphs/eval_response.yaml"  # experiment 3
ASSISTED = "graphs/eval_assisted.yaml"  # experiment 5
LOCALIZATION = "graphs/eval_localization.yaml"  # experiment 6, simulator
EUROC = "graphs/vision_euroc.yaml"  # experiment 6, EuRoC excerpt
MAP_QUALITY = "graphs/eval_map_quality.yaml"  # experiment 7
MAP_QUALITY_DENSE = "graphs/eval_map_quality_dense.yaml"  # experiment 7, depth-filter pipeline
MAP_QUALITY_DENSE_VISION = "graphs/eval_map_quality_dense_vision.yaml"  # experiment 7, the main graph's
MAP_QUALITY_TRUE_POSES = "graphs/eval_map_quality_true_poses.yaml"  # experiment 7, diagnostic: true poses
SOAK = "graphs/soak.yaml"  # tools/soak

# scene files
WIDE_RESPONSE_SCENE = "scenes/emerging_obstacle_wide.yaml"  # experiment 3, wide up-and-down motion
TEXTURED_PYLON = "scenes/assisted_textured_pylon.yaml"
WEAK_PYLON = "scenes/assisted_weak_pylon.yaml"
PERSON = "scenes/assisted_person.yaml"
WIRY_FRAME = "scenes/assisted_wiry_frame.yaml"

# node ids: the graphs include the pipeline (graphs/pipeline/collision_avoidance.yaml) as
# `pipeline`, so its nodes are `pipeline.<id>`; the source, the controller, the flight log and the
# evaluation nodes stand at the top level. graphs/vision_euroc.yaml is flat (flat() gives its ids).
PIPELINE = "pipeline."
SOURCE = "source"  # drone_source: simulator or dataset
GATE = PIPELINE + "gate"  # key_image_gate
SIFT = PIPELINE + "matching.sift"  # graphs/pipeline/sift_matching.yaml
MATCHER = PIPELINE + "matching.matcher"
FLOW = PIPELINE + "matching.flow"  # graphs/pipeline/flow_matching.yaml (the flow variant)
FIVE_POINT = PIPELINE + "five_point"
TRIANGULATOR = PIPELINE + "triangulator"
BPA = PIPELINE + "bpa"
MAP = PIPELINE + "map"
QUERY = PIPELINE + "query"  # the collision check
POSE = PIPELINE + "pose"  # pose_integrator: the IMU-integrated pose
LOG = "log"  # flight_log
QUALITY = "quality"  # map_quality
MONITOR = "monitor"  # resource_monitor
CONTROLLER = "controller"

# the outputs experiment 6 records
RELATIVE_POSE = f"{FIVE_POINT}/relative_pose"
GROUND_TRUTH = f"{SOURCE}/ground_truth"
INTEGRATED_POSE = f"{POSE}/pose"


def flat(name):
    """A node id or output of the pipeline as a graph without the include names it."""
    return name[len(PIPELINE):] if name.startswith(PIPELINE) else name


def variant(graph, suffix):
    """A variant's graph file: graphs/thesis.yaml with suffix "_imu" is graphs/thesis_imu.yaml."""
    if not graph.endswith(".yaml"):
        raise ValueError(f"not a graph file: {graph}")
    return graph[:-len(".yaml")] + suffix + ".yaml"


def param(node, name, value):
    """A `dfg run --set` argument."""
    return f"{node}.{name}={value}"


def span(node, trigger):
    """The name of a node's callbacks in the Chrome trace: node id and the input that fired."""
    return f"{node}:{trigger}"
