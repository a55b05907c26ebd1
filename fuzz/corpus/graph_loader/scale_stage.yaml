# A subgraph: one scale node with its factor as the subgraph's own parameter.
graph: scale_stage
params: {factor: 2.0}
inputs: {in: scale/in}
outputs: {out: scale/out}
nodes:
  scale:
    type: scale
    params: {factor: "${factor}"}
