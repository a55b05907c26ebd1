# The demo graph: a counter feeds a doubler and a slow stage; their stamps are joined again by
# an exact-stamp adder; an accumulator serves a running total that a monitor polls.
graph: demo
description: demo nodes wired together (a source, transforms, a join, a service)
nodes:
  counter:
    type: counter
    params: {count: 50, rate_hz: 100}
  double:
    type: scale
    inputs: {in: counter/out}
    params: {factor: 2}
  slow:
    type: slow
    inputs: {in: {from: counter/out, queue: 8, policy: drop_oldest}}
    params: {cost_ms: 2}
  add:
    type: adder
    inputs: {a: double/out, b: slow/out}
  total:
    type: accumulator
    inputs: {in: add/sum}
  monitor:
    type: monitor
    clients: {total: total/total}
    params: {rate_hz: 20}
  print:
    type: printer
    inputs: {in: monitor/reply}
    params: {every: 5}
