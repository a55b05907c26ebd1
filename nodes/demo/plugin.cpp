// The demo plugin: several node types in one library, registered with DFG_PLUGIN.
#include "accumulator.hpp"
#include "adder.hpp"
#include "counter.hpp"
#include "monitor.hpp"
#include "printer.hpp"
#include "scale.hpp"
#include "slow.hpp"

DFG_PLUGIN(DFG_TYPE(dfg::demo::Counter, "counter"), DFG_TYPE(dfg::demo::Scale, "scale"),
           DFG_TYPE(dfg::demo::Printer, "printer"), DFG_TYPE(dfg::demo::Slow, "slow"),
           DFG_TYPE(dfg::demo::Adder, "adder"), DFG_TYPE(dfg::demo::Accumulator, "accumulator"),
           DFG_TYPE(dfg::demo::Monitor, "monitor"))
