graph: bad_scale_stage
inputs: {in: scale/in}
outputs: {out: scale/out}
nodes:
  scale:
    type: scal
