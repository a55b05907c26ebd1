graph: out_of_tree
clock: deterministic
nodes:
  counter: {type: counter, params: {count: 3, rate_hz: 10}}
  offset: {type: offset, inputs: {in: counter/out}, params: {offset: 100}}
  print: {type: printer, inputs: {in: offset/out}, params: {file: "${OUT}"}}
