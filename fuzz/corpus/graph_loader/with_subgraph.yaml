graph: with_subgraph
nodes:
  counter: {type: counter, params: {count: 3}}
  twice:
    include: scale_stage.yaml
    params: {factor: 3.0}
    inputs: {in: counter/out}
  print:
    type: printer
    inputs: {in: twice/out}
