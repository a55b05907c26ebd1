// The plugin's one export: the node type "offset".
#include "offset.hpp"

DFG_NODE(Offset, "offset")
