# A subgraph whose parameter chooses the subgraph it includes (`include: ${stage}`), after a
# scale node of its own; its default names no file, so a test passes only if the value given by
# the including graph is used.
graph: chosen_stage
params: {stage: not_chosen.yaml, factor: 2.0}
inputs: {in: first/in}
outputs: {out: inner/out}
nodes:
  first:
    type: scale
    params: {factor: "${factor}"}
  inner:
    include: "${stage}"
    inputs: {in: first/out}
