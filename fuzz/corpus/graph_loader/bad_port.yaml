# A graph wired to an output that does not exist: validation names it, with line and column.
graph: bad_port
nodes:
  counter:
    type: counter
  print:
    type: printer
    inputs:
      in: counter/missing
