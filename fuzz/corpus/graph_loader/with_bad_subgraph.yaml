graph: with_bad_subgraph
nodes:
  counter: {type: counter}
  sub:
    include: bad_scale_stage.yaml
    inputs: {in: counter/out}
